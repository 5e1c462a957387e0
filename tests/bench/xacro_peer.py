"""dhx's xacro expansion beside the reference implementation's, on the same files in one run.

The reference (`xacro` on PyPI) is timed in process, warmed, without Python's start-up;
dhx is timed as the whole `dhx xacro FILE` process (start-up, reading, expanding, writing),
so the ratio is conservative for dhx. Medians of interleaved runs.

    python tests/bench/xacro_peer.py target/release/dhx [RUNS]
"""

import pathlib
import statistics
import subprocess
import sys
import sysconfig
import time

import xacro
import xacro.substitution_args


def main():
    dhx = sys.argv[1] if len(sys.argv) > 1 else "target/release/dhx"
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 30
    site = pathlib.Path(sysconfig.get_paths()["purelib"])
    rtb = site / "rtbdata/xacro"
    repo = pathlib.Path(__file__).resolve().parents[2]
    cases = [
        ("ur5 (bundled)", repo / "assets/robots/ur5_description/urdf/ur5.urdf.xacro",
         {"dhx_ur5_description": repo / "assets/robots/ur5_description"}),
        ("dual_panda_example", rtb / "qut_frankie_description/robots/dual_panda_example.urdf.xacro",
         {"qut_frankie_description": rtb / "qut_frankie_description"}),
        ("wx250s", rtb / "trossen_descriptions/urdf/wx250s.urdf.xacro",
         {"interbotix_gazebo": rtb / "trossen_descriptions"}),
    ]
    print(f"{'file':22} {'reference (ms)':>15} {'dhx process (ms)':>17} {'ratio':>7}")
    for name, path, pkgs in cases:
        xacro.substitution_args._eval_find = lambda p, pkgs=pkgs: str(pkgs[p])
        flags = [x for n, d in pkgs.items() for x in ("--package-path", f"{n}={d}")]
        ref, mine = [], []
        for _ in range(runs):
            t = time.perf_counter()
            xacro.process_file(str(path), mappings={}).toprettyxml()
            ref.append(time.perf_counter() - t)
            t = time.perf_counter()
            subprocess.run([dhx, "xacro", str(path), *flags], check=True, capture_output=True)
            mine.append(time.perf_counter() - t)
        r, m = statistics.median(ref) * 1e3, statistics.median(mine) * 1e3
        print(f"{name:22} {r:15.2f} {m:17.2f} {r / m:6.1f}x")


if __name__ == "__main__":
    main()

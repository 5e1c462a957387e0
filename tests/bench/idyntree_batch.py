#!/usr/bin/env python3
"""dhx batch against iDynTree's DH extraction on the same generated URDFs, in one run.

    python3 -m venv target/bench-venv
    target/bench-venv/bin/pip install idyntree numpy
    target/bench-venv/bin/python tests/bench/idyntree_batch.py target/release/dhx [N] [RUNS]

Writes N (default 1000) URDFs of 6 and 7 revolute joints with random origins (positions
within 0.4 m, any orientation) and random unit axes into target/bench-urdfs, their expected
tables once (`dhx batch --update-expect`), then, RUNS times (default 5) in turn:

- iDynTree: one Python process already running, each file loaded with `ModelLoader` and its
  chain extracted with `ExtractDHChainFromModel` (timed inside the process, so Python's
  start-up is not counted against it);
- iDynTree, whole process: the same loop in a fresh Python process (its start-up and the
  `import idyntree` counted, as dhx's start-up is), the way the issue first measured it;
- dhx: the whole `dhx batch DIR --expect EXP --report R.json -j J` process (start-up, reading,
  extraction, verification against each URDF's own FK at 101 poses, comparison with the
  expected table, the report), for J = 1 and 2.

and prints each side's median and fastest time and the ratios of the medians to both of
iDynTree's. The machine is shared: only the ratio, within one run, means anything.
"""

import math
import os
import random
import statistics
import subprocess
import sys
import time
from pathlib import Path

import idyntree.bindings as idt


def urdf(rng: random.Random, n: int) -> str:
    out = ['<?xml version="1.0"?>', '<robot name="gen">']
    out += [f'  <link name="l{k}"/>' for k in range(n + 1)]
    for k in range(n):
        xyz = " ".join(f"{rng.uniform(-0.4, 0.4):.6f}" for _ in range(3))
        rpy = " ".join(f"{rng.uniform(-math.pi, math.pi):.6f}" for _ in range(3))
        v = [rng.gauss(0, 1) for _ in range(3)]
        s = math.sqrt(sum(c * c for c in v))
        axis = " ".join(f"{c / s:.6f}" for c in v)
        out += [
            f'  <joint name="j{k + 1}" type="revolute">',
            f'    <parent link="l{k}"/><child link="l{k + 1}"/>',
            f'    <origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>',
            '    <limit lower="-3.1" upper="3.1" effort="10" velocity="1"/>',
            "  </joint>",
        ]
    out.append("</robot>")
    return "\n".join(out) + "\n"


def generate(folder: Path, count: int) -> list[tuple[Path, int]]:
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("*.urdf"):
        old.unlink()
    rng = random.Random(20261216)
    files = []
    for i in range(count):
        n = 6 + i % 2
        path = folder / f"r{i:04}.urdf"
        path.write_text(urdf(rng, n))
        files.append((path, n))
    return files


def idyntree_loop(files: list[tuple[Path, int]]) -> float:
    start = time.perf_counter()
    for path, n in files:
        loader = idt.ModelLoader()
        if not loader.loadModelFromFile(str(path)):
            raise SystemExit(f"iDynTree could not load {path}")
        chain = idt.DHChain()
        if not idt.ExtractDHChainFromModel(loader.model(), "l0", f"l{n}", chain):
            raise SystemExit(f"iDynTree could not extract {path}")
    return time.perf_counter() - start


def peer_process(folder: Path) -> float:
    """The iDynTree loop over `folder`'s URDFs in a Python process of its own."""
    return timed_run([sys.executable, __file__, "--peer-loop", str(folder)])


def timed_run(cmd: list[str]) -> float:
    start = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    took = time.perf_counter() - start
    if r.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({r.returncode}): {r.stderr[-2000:]}")
    return took


def main() -> None:
    if sys.argv[1] == "--peer-loop":
        found = sorted(Path(sys.argv[2]).glob("r*.urdf"))
        idyntree_loop([(p, 6 + int(p.stem[1:]) % 2) for p in found])
        return
    dhx = sys.argv[1]
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    root = Path("target/bench-urdfs")
    files = generate(root / "robots", count)
    expect, report = root / "expect", root / "report.json"
    timed_run([dhx, "batch", str(root / "robots"), "--expect", str(expect), "--update-expect"])
    times: dict[str, list[float]] = {
        "idyntree": [],
        "idyntree, whole process": [],
        "dhx -j 1": [],
        "dhx -j 2": [],
    }
    for _ in range(runs):
        times["idyntree"].append(idyntree_loop(files))
        times["idyntree, whole process"].append(peer_process(root / "robots"))
        for j in (1, 2):
            times[f"dhx -j {j}"].append(
                timed_run([dhx, "batch", str(root / "robots"), "--expect", str(expect),
                         "--report", str(report), "-j", str(j)])
            )
    print(f"{count} URDFs of 6 and 7 revolute joints, {runs} runs, {os.cpu_count()} cores")
    peer = statistics.median(times["idyntree"])
    whole = statistics.median(times["idyntree, whole process"])
    for name, t in times.items():
        med = statistics.median(t)
        line = f"{name:24} median {med * 1e3:8.1f} ms  fastest {min(t) * 1e3:8.1f} ms"
        if name.startswith("dhx"):
            line += (
                f"  {peer / med:5.2f}x iDynTree's loop, {whole / med:5.2f}x its whole process"
                f"  ({med / count * 1e3:.3f} ms a robot)"
            )
        print(line)


if __name__ == "__main__":
    main()

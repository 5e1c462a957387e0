"""Conformance of dhx's own xacro expansion with the reference implementation.

Every xacro robot description shipped by the registry packages installed beside this script
(`rtb-data`, `robosuite`, `example-robot-data`), and dhx's own under `assets/robots`, is
expanded twice: by the reference `xacro`
package (PyPI, 2.x) and by `dhx xacro`. Both URDFs are loaded in Pinocchio and the placement
of every frame is compared at seeded random joint positions: they must agree within 1e-12
(the same kinematics, not necessarily the same text). Then `dhx extract` reads the xacro file
itself, and its DH table's forward kinematics must equal Pinocchio's on the reference
expansion within 1e-9 m and 1e-9 rad.

Files that define only macros (no `<link>` in the reference expansion) are expanded by both
and counted apart; files the reference cannot expand either are listed with its reason. A
robot without a movable joint has no DH table and is listed as such.

    python tests/conformance/xacro_fk.py path/to/dhx
"""

import json
import math
import pathlib
import re
import subprocess
import sys
import sysconfig

import numpy as np
import pinocchio as pin
import xacro
import xacro.substitution_args

from dh_fk import dh_fk, errors

FRAME_TOL = 1e-12
DH_TOL = 1e-9
SAMPLES = 20


def site_roots():
    out = []
    for base in {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}:
        for rel in ("rtbdata", "robosuite/models/assets", "cmeel.prefix/share/example-robot-data"):
            d = pathlib.Path(base) / rel
            if d.is_dir():
                out.append(d)
    if not out:
        sys.exit("none of rtb-data, robosuite, example-robot-data is installed")
    return out


def packages(roots, wanted):
    """Package name -> folder: the folders whose package.xml names the package, the folders
    named after it (the shallowest first, as rtb-data ships packages without package.xml
    files), and the few names whose
    folder is called otherwise (the Robotics Toolbox maps the KUKA ones the same way)."""
    found = {}
    for root in roots:
        level = [root]
        for _ in range(5):
            nxt = []
            for d in level:
                for c in sorted(p for p in d.iterdir() if p.is_dir()):
                    found.setdefault(c.name, c)
                    manifest = c / "package.xml"
                    if manifest.is_file():
                        m = re.search(r"<name>\s*([^<\s]+)\s*</name>", manifest.read_text())
                        if m:
                            found.setdefault(m.group(1), c)
                    nxt.append(c)
            level = nxt
    for name in wanted:
        if name in found:
            continue
        # kuka_kr6_support is the folder kuka_description/kuka_kr6; abb_irb140 is
        # abb_irb140_description; ridgeback_description is clearpath_ridgeback_description
        for candidate in (name.removesuffix("_support"), name + "_description", "clearpath_" + name):
            if candidate in found:
                found[name] = found[candidate]
                break
    return {n: found[n] for n in wanted if n in found}


def reference(path, pkgs):
    xacro.substitution_args._eval_find = lambda pkg: str(pkgs[pkg])
    doc = xacro.process_file(str(path), mappings={})
    return doc.toprettyxml(indent="  ")


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def joint_q(model, rng):
    """A random configuration, and each 1-dof joint's coordinate by name."""
    q = pin.neutral(model)
    by_name = {}
    for j, name in zip(model.joints[1:], model.names[1:]):
        if j.nq == 1:
            lo, hi = model.lowerPositionLimit[j.idx_q], model.upperPositionLimit[j.idx_q]
            if not (np.isfinite(lo) and np.isfinite(hi)) or hi <= lo:
                lo, hi = -math.pi, math.pi
            v = rng.uniform(lo, hi)
            q[j.idx_q] = v
        elif j.nq == 2:
            v = rng.uniform(-math.pi, math.pi)
            q[j.idx_q], q[j.idx_q + 1] = math.cos(v), math.sin(v)
        else:
            continue
        by_name[name] = v
    return q, by_name


def configure(model, by_name):
    q = pin.neutral(model)
    for j, name in zip(model.joints[1:], model.names[1:]):
        if name not in by_name:
            continue
        v = by_name[name]
        if j.nq == 1:
            q[j.idx_q] = v
        elif j.nq == 2:
            q[j.idx_q], q[j.idx_q + 1] = math.cos(v), math.sin(v)
    return q


def compare_frames(ref_text, dhx_text, rng):
    a = pin.buildModelFromXML(ref_text)
    b = pin.buildModelFromXML(dhx_text)
    fa = sorted(f.name for f in a.frames)
    fb = sorted(f.name for f in b.frames)
    if fa != fb:
        only = sorted(set(fa) ^ set(fb))
        raise RuntimeError(f"frames differ: {only[:6]}")
    if list(a.names) != list(b.names):
        raise RuntimeError("joints differ")
    da, db = a.createData(), b.createData()
    worst = 0.0
    for _ in range(SAMPLES):
        qa, by_name = joint_q(a, rng)
        qb = configure(b, by_name)
        pin.framesForwardKinematics(a, da, qa)
        pin.framesForwardKinematics(b, db, qb)
        for f in a.frames:
            ma = da.oMf[a.getFrameId(f.name)].homogeneous
            mb = db.oMf[b.getFrameId(f.name)].homogeneous
            worst = max(worst, float(np.max(np.abs(ma - mb))))
    return a, len(a.frames), a.nq, worst


def check_dh(model, doc, rng):
    data = model.createData()
    base, tip = doc["chain"]["base"], doc["chain"]["tip"]
    names = [j["name"] for j in doc["joints"]]
    worst_p = worst_r = 0.0
    for k in range(SAMPLES + 1):
        q = []
        for j in doc["joints"]:
            lo, hi = j.get("limits", [-math.pi, math.pi])
            q.append(0.0 if k == 0 else rng.uniform(lo, hi))
        full = configure(model, dict(zip(names, q)))
        pin.framesForwardKinematics(model, data, full)
        rel = data.oMf[model.getFrameId(base)].inverse() * data.oMf[model.getFrameId(tip)]
        p, r = errors(dh_fk(doc, q), rel.homogeneous)
        # a double's precision where the tip is far away (a mobile base's 1e6 m travel)
        p /= max(1.0, float(np.linalg.norm(rel.translation)))
        worst_p, worst_r = max(worst_p, p), max(worst_r, r)
    return worst_p, worst_r


def extract(dhx, path, flags):
    """The DH documents of the file's arms: the default chain, or each arm's when the tip is
    ambiguous (several equal arms)."""
    r = run([dhx, "extract", str(path), "--format", "json", *flags])
    if r.returncode == 0:
        return [json.loads(r.stdout)], None
    if "the tip is ambiguous" in r.stderr:
        tips = re.findall(r"→ (\S+) \(", r.stderr.split("branch apart:", 1)[1].split(";")[0])
        docs = []
        for tip in tips:
            t = run([dhx, "extract", str(path), "--format", "json", "--tip", tip, *flags])
            if t.returncode != 0:
                return None, t.stderr.strip()
            docs.append(json.loads(t.stdout))
        return docs, None
    return None, r.stderr.strip()


def main():
    dhx = sys.argv[1] if len(sys.argv) > 1 else "target/release/dhx"
    roots = site_roots()
    # dhx's own xacro fixtures too: the reference must expand them as dhx does
    repo = pathlib.Path(__file__).resolve().parents[2]
    roots.append(repo / "assets/robots")
    files = sorted(p for root in roots for p in root.rglob("*.xacro"))
    wanted = set()
    for f in files:
        wanted.update(re.findall(r"\$\(find ([^)\s]+)\)", f.read_text(errors="replace")))
    pkgs = packages(roots, wanted)
    flags = [x for n, d in sorted(pkgs.items()) for x in ("--package-path", f"{n}={d}")]
    rng = np.random.default_rng(20121)
    robots = extracted = macros = failed = 0
    refused = []
    for f in files:
        label = str(f).split("site-packages/")[-1].replace(str(repo) + "/", "")
        try:
            ref = reference(f, pkgs)
        except Exception as e:  # the reference cannot expand it either
            r = run([dhx, "xacro", str(f), *flags])
            same = "also refused" if r.returncode != 0 else "dhx expands it"
            refused.append(f"{label}: the reference fails ({type(e).__name__}: {e}); {same}")
            print(f"skip {label}: reference: {type(e).__name__}: {str(e)[:120]}; dhx: {same}")
            continue
        r = run([dhx, "xacro", str(f), *flags])
        if r.returncode != 0:
            print(f"FAIL {label}: the reference expands it, dhx does not: {r.stderr.strip()}")
            failed += 1
            continue
        if "<link" not in ref:
            macros += 1
            print(f"ok   {label}: macros only (no <link>); both expand it")
            continue
        try:
            pin.buildModelFromXML(ref)
        except Exception as e:
            d = run([dhx, "extract", str(f), *flags])
            same = "dhx refuses it too" if d.returncode != 0 else "BUT dhx extracts it"
            refused.append(f"{label}: the reference's expansion is not a valid URDF (Pinocchio: {e}); {same}")
            print(f"{'ok  ' if d.returncode else 'FAIL'} {label}: the reference's expansion is not a valid URDF; {same}: {d.stderr.strip()[:160]}")
            failed += d.returncode == 0
            continue
        robots += 1
        try:
            model, nframes, nq, worst = compare_frames(ref, r.stdout, rng)
        except Exception as e:
            print(f"FAIL {label}: {type(e).__name__}: {e}")
            failed += 1
            continue
        if worst > FRAME_TOL:
            print(f"FAIL {label}: frames differ by {worst:.1e}")
            failed += 1
            continue
        docs, why = extract(dhx, f, flags)
        if docs is None:
            if "no revolute or prismatic joint" in why or "no movable" in why:
                refused.append(f"{label}: no movable joint, so no DH table")
                print(f"ok   {label}: {nframes} frames equal ({worst:.1e}); no movable joint: no DH table")
                continue
            print(f"FAIL {label}: {nframes} frames equal, but dhx extract fails: {why}")
            failed += 1
            continue
        parts = []
        bad = False
        for doc in docs:
            p, rot = check_dh(model, doc, rng)
            bad |= max(p, rot) > DH_TOL
            parts.append(f"{len(doc['joints'])} joints to {doc['chain']['tip']}: {p:.1e} (m per m of reach) {rot:.1e} rad")
        if bad:
            print(f"FAIL {label}: DH FK differs from the reference: {'; '.join(parts)}")
            failed += 1
            continue
        extracted += 1
        print(f"ok   {label}: {nframes} frames equal ({worst:.1e}); {'; '.join(parts)}")
    print(
        f"\n{robots} robots ({extracted} extracted), {macros} macro files, "
        f"{len(refused)} listed apart, {failed} failed, of {len(files)} xacro files"
    )
    for r in refused:
        print(f"  apart: {r}")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

"""Robots built as B-rep solids by a real CAD kernel (OpenCASCADE, through pip's `cadquery`)
from published DH tables, exported by the kernel's own writers, and read back by dhx.

Each robot of `assets/published-dh.json` becomes one solid per link: a hub coaxial with each
joint axis on either side of the mating plane (equal radii: Autodesk Inventor's "Insert"), a
bore in the child's hub, beams between a link's hubs (which may cross a mating face, as
material does in real parts), a base plate and a tool flange with a bolt circle. Each is
written in millimetres as a folder of STL parts (coarse and fine tessellation) and as one
GLB (the kernel's glTF writer, one primitive per face), then `dhx axes` reads each and every
axis is compared with the table's: angle (rad) and distance of the found point from the true
axis (as a fraction of the robot's reach), and the tool point against the flange centre.

    pip install cadquery
    python tests/cad_kernel/build_robots.py target/release/dhx OUT_DIR

It prints one line per export and the worst figures, and fails (exit 1) where dhx errs or
any export misses issue 13's limits: every axis within 1e-6 rad and 1e-6 of the reach, the
tool point at the flange centre within 1e-6 of the reach. First
figures (2026-12-17, cadquery 2.8.0): every export within 1.3e-8 rad and 3.7e-9 of the
reach. Before the axis fit left out circles that disagree at the data's precision, the
PUMA's GLB was at 7.5e-5 rad and 3.3e-5 (its J2 and J3 rims, cut by the beam crossing the
mating face, fitted with residuals of 2e-4 m, 1e5 times the clean rims'). The flange face is put on the last axis beyond the last hub (the
truth of the tool point is its centre), not at the published tool frame: dhx's flange rule
finds it within 1.4e-8 of the reach, where the earlier
rule (the outermost free circle) took a bolt hole 5.3e-2 of the reach off the axis.
"""

import json
import math
import pathlib
import subprocess
import sys

import cadquery as cq
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
MM = 1000.0
# issue 13's limits: 1e-6 rad, 1e-6 of the robot's size
LIMIT = 1e-6


def dh(theta, d, a, alpha):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def frames(rows):
    out = [np.eye(4)]
    for r in rows:
        out.append(out[-1] @ dh(r["theta"], r["d"], r["a"], r["alpha"]))
    return out


def cylinder(p0, p1, radius):
    """A solid cylinder from p0 to p1 (mm)."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    plane = cq.Plane(origin=tuple(p0), xDir=tuple(perpendicular(axis)), normal=tuple(axis / length))
    return cq.Workplane(plane).circle(radius).extrude(length)


def perpendicular(v):
    v = v / np.linalg.norm(v)
    t = np.array([1.0, 0, 0]) if abs(v[0]) < 0.9 else np.array([0, 1.0, 0])
    x = t - v * (t @ v)
    return x / np.linalg.norm(x)


def robot_parts(rows, tool):
    """The link solids (mm) and the true axes and flange centre (m)."""
    fs = frames(rows)
    n = len(rows)
    reach = sum(abs(r["a"]) + abs(r["d"]) for r in rows) + tool
    r_hub, h = 0.05 * reach, 0.06 * reach
    axes = [(fs[i][:3, 3], fs[i][:3, 2]) for i in range(n)]
    # mating points: along each axis, moved off a previous joint's mating point they coincide with
    mates = []
    for i, (p, z) in enumerate(axes):
        q = p.copy()
        while any(np.linalg.norm(q - m) < 2.5 * h for m in mates):
            q = q + z * 1.2 * h
        mates.append(q)
    parts = [None] * (n + 1)

    def add(k, solid):
        parts[k] = solid if parts[k] is None else parts[k].union(solid)

    for i, ((p, z), q) in enumerate(zip(axes, mates)):
        add(i, cylinder((q - z * h) * MM, q * MM, r_hub * MM))
        add(i + 1, cylinder(q * MM, (q + z * h) * MM, r_hub * MM))
    # beams between each link's two hubs (the child side of joint i, the parent side of i+1)
    for i in range(1, n):
        a = mates[i - 1] + axes[i - 1][1] * h * 0.5
        b = mates[i] - axes[i][1] * h * 0.5
        if np.linalg.norm(b - a) > 1e-6:
            add(i, cylinder(a * MM, b * MM, 0.35 * r_hub * MM))
    # a base plate under joint 1, a flange with a bolt circle at the tool point
    p1, z1 = axes[0]
    add(0, cylinder((mates[0] - z1 * h * 1.5) * MM, (mates[0] - z1 * h) * MM, 2.0 * r_hub * MM))
    end = fs[n]
    zt = axes[n - 1][1]
    # the flange face beyond the last hub, on the last axis (the truth of the tool point)
    centre = mates[n - 1] + zt * (h + 0.05 * reach)
    back = centre - zt * 0.02 * reach
    flange = cylinder(back * MM, centre * MM, 1.4 * r_hub * MM)
    x = end[:3, 0]
    y = np.cross(zt, x)
    for k in range(6):
        ang = k * math.pi / 3
        c = centre + (x * math.cos(ang) + y * math.sin(ang)) * 1.05 * r_hub
        flange = flange.cut(cylinder((c - zt * 0.03 * reach) * MM, (c + zt * 0.001 * reach) * MM, 0.12 * r_hub * MM))
    add(n, flange)
    last = mates[n - 1] + axes[n - 1][1] * h
    if np.linalg.norm(back - last) > 1e-6:
        add(n, cylinder(last * MM, back * MM, 0.35 * r_hub * MM))
    # the child's bore at each mating face
    for i, ((p, z), q) in enumerate(zip(axes, mates)):
        parts[i + 1] = parts[i + 1].cut(cylinder(q * MM, (q + z * 0.5 * h) * MM, 0.4 * r_hub * MM))
    return parts, axes, centre, reach


def export(parts, out, fine):
    out.mkdir(parents=True, exist_ok=True)
    tol, ang = (0.01, 0.05) if fine else (0.2, 0.3)
    for k, p in enumerate(parts):
        cq.exporters.export(p, str(out / f"{k:02d}_link{k}.stl"), tolerance=tol, angularTolerance=ang)


def export_glb(parts, path):
    asm = cq.Assembly()
    for k, p in enumerate(parts):
        asm.add(p, name=f"{k:02d}_link{k}")
    asm.export(str(path))


# OpenCASCADE's glTF writer turns the model's Z-up frame to glTF's Y-up (-90 deg about X)
Y_UP = np.array([[1.0, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])


def compare(dhx, path, axes, centre, reach, extra, turn=np.eye(3)):
    axes = [(turn @ p, turn @ z) for p, z in axes]
    centre = turn @ centre
    r = subprocess.run([dhx, "axes", str(path), *extra], capture_output=True, text=True)
    if r.returncode != 0:
        return f"dhx exited {r.returncode}: {r.stderr.strip()[:300]}", None
    doc = json.loads(r.stdout)
    worst_angle = worst_offset = 0.0
    # each error in units of the axis' own stated 1σ (`sigma_direction`, `sigma_position`)
    sigmas = 0.0
    for (p, z), found in zip(axes, doc["axes"]):
        d = np.array(found["direction"], float)
        d /= np.linalg.norm(d)
        q = np.array(found["point"], float)
        angle = math.atan2(np.linalg.norm(np.cross(d, z)), abs(d @ z))
        worst_angle = max(worst_angle, angle)
        off = (q - p) - z * ((q - p) @ z)
        worst_offset = max(worst_offset, np.linalg.norm(off) / reach)
        sd, sp = found.get("sigma_direction"), found.get("sigma_position")
        if not (sd and sp):
            return f"axis {found.get('name')} states no sigma", None
        sigmas = max(sigmas, angle / sd, np.linalg.norm(off) / sp)
    tp = doc.get("tool_point")
    tool_err = np.linalg.norm(np.array(tp, float) - centre) / reach if tp else float("nan")
    return None, (worst_angle, worst_offset, tool_err, sigmas)


def main():
    dhx, out = sys.argv[1], pathlib.Path(sys.argv[2])
    doc = json.loads((REPO / "assets/published-dh.json").read_text())
    tools = {"puma560": 0.05625, "kuka_kr5_arc": 0.0, "ur5": 0.0}
    worst = [0.0, 0.0, 0.0, 0.0]
    failures = []
    for robot in doc["robots"]:
        name = robot["name"]
        parts, axes, centre, reach = robot_parts(robot["joints"], tools.get(name, 0.0))
        for label, make, extra in [
            ("stl-coarse", lambda d: export(parts, d, False), ["--units", "mm"]),
            ("stl-fine", lambda d: export(parts, d, True), ["--units", "mm"]),
            ("glb", None, ["--units", "mm"]),
        ]:
            if make is None:
                path = out / f"{name}.glb"
                export_glb(parts, path)
            else:
                path = out / f"{name}-{label}"
                make(path)
            turn = Y_UP if make is None else np.eye(3)
            err, fig = compare(dhx, path, axes, centre, reach, extra, turn)
            if err:
                failures.append(f"{name} {label}: {err}")
                continue
            a, o, t, k = fig
            worst = [max(worst[0], a), max(worst[1], o), max(worst[2], t if t == t else 0.0), max(worst[3], k)]
            print(f"{name:14s} {label:10s} axis angle {a:.1e} rad, offset {o:.1e} x reach, tool {t:.1e} x reach, worst error {k:.2f} of its sigma")
            # issue 13's limits: 1e-6 rad and 1e-6 of the size, for every export; and every
            # axis within 4 of its stated sigma (an honest 1-sigma: a Rayleigh error passes
            # 4 sigma once in 3,000 axes)
            pinned = [("axis angle", a, LIMIT), ("axis offset", o, LIMIT), ("tool point", t, LIMIT), ("error over its sigma", k, 4.0)]
            for what, value, limit in pinned:
                if not value <= limit:
                    failures.append(f"{name} {label}: {what} {value:.1e} over {limit:.0e}")
    print(f"worst: axis angle {worst[0]:.1e} rad, offset {worst[1]:.1e} x reach, tool point {worst[2]:.1e} x reach, an error of {worst[3]:.2f} sigma")
    for f in failures:
        print(f"FAIL {f}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

"""Robots built as B-rep solids by a real CAD kernel (OpenCASCADE, through pip's `cadquery`)
from DH tables, exported by the kernel's own writers, and read back by dhx.

Each robot becomes one solid per link: a hub coaxial with each joint axis on either side of
the mating plane (equal radii: Autodesk Inventor's "Insert"), a bore in the child's hub, beams
between a link's hubs (which may cross a mating face, as material does in real parts, cutting
its rims into arcs), a base plate and a tool flange with a bolt circle. The robots: the three
of `assets/published-dh.json` in millimetres as they are; the same three in metres with the
distractors of real parts (chamfered hub ends, a motor can beside every joint, parallel to
its axis and cut by the hub it leans on, fillets on the base plate and the flange rim); and
three random 6-axis arms (right-angle and zero twists, one oblique; seeded) with every
distractor, in mm, m and mm. Each is written as a folder of STL parts (coarse and fine
tessellation) and as one GLB (the kernel's glTF writer, one primitive per face, Y-up): 27
exports. Then, for each, `dhx axes` (with `--units mm` for the mm ones) gives every axis,
compared with the table's: angle (rad) and distance of the found point from the true axis
(as a fraction of the robot's reach), each against its own stated sigma, and the tool point
against the flange centre; and `dhx extract -f json` gives the DH table, whose forward
kinematics must move the last part as the true axes do (points a fifth of the reach around
the flange, 25 random joint positions).

    pip install cadquery
    python tests/cad_kernel/build_robots.py target/release/dhx OUT_DIR

It prints one line per export and the worst figures, and fails (exit 1) where dhx errs or
any export misses issue 13's limits: every axis within 1e-6 rad and 1e-6 of the reach, the
tool point at the flange centre within 1e-6 of the reach, the last part's FK within 1e-5 of
the reach, every axis within 4 of its stated sigma. Figures (2026-12-22, cadquery 2.8.0, all
27 exports): every axis within 2.1e-8 rad and 3.7e-9 of the reach, the tool point within
2.6e-8, the last part's FK within 3.2e-8, the worst axis error 0.34 of its sigma. Before the
axis fit left out circles that disagree at the data's precision, the PUMA's GLB was at
7.5e-5 rad and 3.3e-5 (its J2 and J3 rims, cut by the beam crossing the mating face, fitted
with residuals of 2e-4 m, 1e5 times the clean rims'). The flange face is put on the last axis
beyond the last hub (the truth of the tool point is its centre), not at the published tool
frame: the earlier tool rule (the outermost free circle) took a bolt hole 5.3e-2 of the reach
off the axis. The exports with distractors take about 10 s each to build (the kernel's
booleans and fillets).
"""

import json
import math
import pathlib
import subprocess
import sys

import cadquery as cq
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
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
    """A solid cylinder from p0 to p1 (model units)."""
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


def cone(p0, p1, r0, r1):
    """A solid frustum from p0 (radius r0) to p1 (radius r1), model units."""
    p0, p1 = np.asarray(p0, float), np.asarray(p1, float)
    axis = p1 - p0
    length = float(np.linalg.norm(axis))
    return cq.Workplane(obj=cq.Solid.makeCone(r0, r1, length, cq.Vector(*p0), cq.Vector(*(axis / length))))


def hub(p_far, p_mate, radius, chamfer):
    """A hub from its far end to its mating face; with `chamfer`, its far rim chamfered by that
    length (a frustum: two more circles on the axis, at the hub's radius and below it)."""
    p_far, p_mate = np.asarray(p_far, float), np.asarray(p_mate, float)
    if not chamfer:
        return cylinder(p_far, p_mate, radius)
    z = (p_mate - p_far) / np.linalg.norm(p_mate - p_far)
    return cylinder(p_far + z * chamfer, p_mate, radius).union(cone(p_far, p_far + z * chamfer, radius - chamfer, radius))


def random_table(seed):
    """A 6-axis DH table of the kinds real arms have: each twist a right angle or zero (and
    one oblique), lengths up to 0.45 m, any home angles."""
    rng = np.random.default_rng(seed)
    rows = []
    for i in range(6):
        alpha = float(rng.choice([0.0, math.pi / 2, -math.pi / 2])) if i != 2 else float(rng.uniform(0.4, 1.2))
        a = float(rng.uniform(0.05, 0.45)) if rng.random() < 0.6 else 0.0
        d = float(rng.uniform(0.05, 0.35)) if rng.random() < 0.6 or alpha == 0.0 else 0.0
        rows.append({"theta": float(rng.uniform(-math.pi, math.pi)), "d": d, "a": a, "alpha": alpha})
    return rows


def robot_parts(rows, tool, scale, extras):
    """The link solids (in model units: `scale` of them a metre) and the true axes and flange
    centre (m). With `extras`, the distractors of real parts: chamfered hub ends, a motor can
    beside each joint (parallel to its axis, off it, cut by the hub it leans on), and fillets on
    the base plate and the flange rim."""
    S = scale
    fs = frames(rows)
    n = len(rows)
    reach = sum(abs(r["a"]) + abs(r["d"]) for r in rows) + tool
    r_hub, h = 0.05 * reach, 0.06 * reach
    chamfer = 0.08 * r_hub * S if extras else 0.0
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
        add(i, hub((q - z * h) * S, q * S, r_hub * S, chamfer))
        add(i + 1, hub((q + z * h) * S, q * S, r_hub * S, chamfer))
        if extras:
            # a motor can on the parent, beside the hub, parallel to the axis
            side = perpendicular(z)
            c = q + side * 1.45 * r_hub
            add(i, cylinder((c - z * 0.9 * h) * S, (c - z * 0.2 * h) * S, 0.6 * r_hub * S))
    # beams between each link's two hubs (the child side of joint i, the parent side of i+1)
    for i in range(1, n):
        a = mates[i - 1] + axes[i - 1][1] * h * 0.5
        b = mates[i] - axes[i][1] * h * 0.5
        if np.linalg.norm(b - a) > 1e-6:
            add(i, cylinder(a * S, b * S, 0.35 * r_hub * S))
    # a base plate under joint 1, a flange with a bolt circle at the tool point
    p1, z1 = axes[0]
    plate = cylinder((mates[0] - z1 * h * 1.5) * S, (mates[0] - z1 * h) * S, 2.0 * r_hub * S)
    if extras:
        plate = plate.edges(cq.selectors.DirectionMinMaxSelector(cq.Vector(*(-z1)), True)).fillet(0.1 * r_hub * S)
    add(0, plate)
    end = fs[n]
    zt = axes[n - 1][1]
    # the flange face beyond the last hub, on the last axis (the truth of the tool point)
    centre = mates[n - 1] + zt * (h + 0.05 * reach)
    back = centre - zt * 0.02 * reach
    flange = cylinder(back * S, centre * S, 1.4 * r_hub * S)
    if extras:
        flange = flange.edges(cq.selectors.DirectionMinMaxSelector(cq.Vector(*(-zt)), True)).fillet(0.05 * r_hub * S)
    x = end[:3, 0]
    y = np.cross(zt, x)
    for k in range(6):
        ang = k * math.pi / 3
        c = centre + (x * math.cos(ang) + y * math.sin(ang)) * 1.05 * r_hub
        flange = flange.cut(cylinder((c - zt * 0.03 * reach) * S, (c + zt * 0.001 * reach) * S, 0.12 * r_hub * S))
    add(n, flange)
    last = mates[n - 1] + axes[n - 1][1] * h
    if np.linalg.norm(back - last) > 1e-6:
        add(n, cylinder(last * S, back * S, 0.35 * r_hub * S))
    # the child's bore at each mating face
    for i, ((p, z), q) in enumerate(zip(axes, mates)):
        parts[i + 1] = parts[i + 1].cut(cylinder(q * S, (q + z * 0.5 * h) * S, 0.4 * r_hub * S))
    return parts, axes, centre, reach


def export(parts, out, fine, scale):
    out.mkdir(parents=True, exist_ok=True)
    # chord and angle tolerances: 0.01 mm and 0.2 mm of chord, in model units
    tol, ang = (1e-5 * scale, 0.05) if fine else (2e-4 * scale, 0.3)
    for k, p in enumerate(parts):
        cq.exporters.export(p, str(out / f"{k:02d}_link{k}.stl"), tolerance=tol, angularTolerance=ang)


def export_glb(parts, path, scale):
    asm = cq.Assembly()
    for k, p in enumerate(parts):
        asm.add(p, name=f"{k:02d}_link{k}")
    # the writer's chord tolerance, 0.1 mm in model units (cadquery's default is 0.1 unit)
    asm.export(str(path), tolerance=1e-4 * scale)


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


def screw(p, z, angle):
    """The rigid motion turning by `angle` about the line through p along unit z."""
    k = np.array([[0, -z[2], z[1]], [z[2], 0, -z[0]], [-z[1], z[0], 0]])
    r = np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * (k @ k)
    out = np.eye(4)
    out[:3, :3] = r
    out[:3, 3] = p - r @ p
    return out


def last_part_fk(dhx, path, axes, centre, reach, extra, seed):
    """The worst distance (a fraction of the reach), over random joint positions, between where
    dhx's DH table moves the last part and where the true axes move it: the table's
    `base · A1(q1)…An(qn) · tool` against its home pose, and the product of turns about the
    true axes, on points spread a fifth of the reach around the flange centre."""
    r = subprocess.run([dhx, "extract", str(path), "-f", "json", "-q", *extra], capture_output=True, text=True)
    if r.returncode != 0:
        return f"dhx extract exited {r.returncode}: {r.stderr.strip()[:300]}", None
    doc = json.loads(r.stdout)
    if doc["convention"] != "standard" or len(doc["joints"]) != len(axes):
        return f"dhx extract gave {len(doc['joints'])} {doc['convention']} rows for {len(axes)} axes", None
    base, tool = np.array(doc["base"], float), np.array(doc["tool"], float)
    rows = doc["joints"]

    def fk(q):
        t = base
        for j, qi in zip(rows, q):
            t = t @ dh(j["theta"] + j["sign"] * qi, j["d"], j["a"], j["alpha"])
        return t @ tool

    home = fk(np.zeros(len(rows)))
    # each DH Z at home (standard: joint i turns about Z of frame i-1) against the true axis
    t, signs = base, []
    for j, (p, z) in zip(rows, axes):
        signs.append(1.0 if t[:3, 2] @ z > 0 else -1.0)
        t = t @ dh(j["theta"], j["d"], j["a"], j["alpha"])
    points = [centre] + [centre + 0.2 * reach * s * e for e in np.eye(3) for s in (1.0, -1.0)]
    points = np.array([np.append(x, 1.0) for x in points]).T
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(25):
        q = rng.uniform(-math.pi, math.pi, len(rows))
        moved = fk(q) @ np.linalg.inv(home)
        truth = np.eye(4)
        for (p, z), s, qi in zip(axes, signs, q):
            truth = truth @ screw(p, z, s * qi)
        worst = max(worst, float(np.max(np.linalg.norm((moved @ points - truth @ points)[:3], axis=0))) / reach)
    return None, worst


# the published robots in mm as they are (the first figures), then with every distractor in
# metres, and three random arms with every distractor (mm, m, mm)
def cases(doc):
    tools = {"puma560": 0.05625, "kuka_kr5_arc": 0.0, "ur5": 0.0}
    for robot in doc["robots"]:
        yield robot["name"], robot["joints"], tools.get(robot["name"], 0.0), "mm", False
    for robot in doc["robots"]:
        yield robot["name"] + "+extras", robot["joints"], tools.get(robot["name"], 0.0), "m", True
    for k, unit in zip((1, 2, 3), ("mm", "m", "mm")):
        yield f"random{k}", random_table(k), 0.0, unit, True


def main():
    dhx, out = sys.argv[1], pathlib.Path(sys.argv[2])
    doc = json.loads((REPO / "assets/published-dh.json").read_text())
    worst = [0.0, 0.0, 0.0, 0.0, 0.0]
    failures = []
    count = 0
    for name, rows, tool, unit, extras in cases(doc):
        scale = 1000.0 if unit == "mm" else 1.0
        parts, axes, centre, reach = robot_parts(rows, tool, scale, extras)
        units = ["--units", "mm"] if unit == "mm" else []
        for label in ("stl-coarse", "stl-fine", "glb"):
            if label == "glb":
                path = out / f"{name}-{unit}.glb"
                export_glb(parts, path, scale)
                turn = Y_UP
            else:
                path = out / f"{name}-{unit}-{label}"
                export(parts, path, label == "stl-fine", scale)
                turn = np.eye(3)
            count += 1
            err, fig = compare(dhx, path, axes, centre, reach, units, turn)
            if err:
                failures.append(f"{name} {unit} {label}: {err}")
                continue
            turned = [(turn @ p, turn @ z) for p, z in axes]
            err, fk_err = last_part_fk(dhx, path, turned, turn @ centre, reach, units, count)
            if err:
                failures.append(f"{name} {unit} {label}: {err}")
                continue
            a, o, t, k = fig
            fig = (a, o, t if t == t else 0.0, k, fk_err)
            worst = [max(w, f) for w, f in zip(worst, fig)]
            print(
                f"{name:20s} {unit:2s} {label:10s} axis angle {a:.1e} rad, offset {o:.1e} x reach, tool {t:.1e} x reach, "
                f"last part's FK {fk_err:.1e} x reach, worst error {k:.2f} of its sigma"
            )
            # issue 13's limits: 1e-6 rad and 1e-6 of the size for every axis and the tool
            # point, 1e-5 of the size for the last part's FK; and every axis within 4 of its
            # stated sigma (an honest 1-sigma: a Rayleigh error passes 4 sigma once in 3,000 axes)
            pinned = [
                ("axis angle", a, LIMIT),
                ("axis offset", o, LIMIT),
                ("tool point", t, LIMIT),
                ("last part's FK", fk_err, 10 * LIMIT),
                ("error over its sigma", k, 4.0),
            ]
            for what, value, limit in pinned:
                if not value <= limit:
                    failures.append(f"{name} {unit} {label}: {what} {value:.1e} over {limit:.0e}")
    print(
        f"{count} exports; worst: axis angle {worst[0]:.1e} rad, offset {worst[1]:.1e} x reach, tool point "
        f"{worst[2]:.1e} x reach, last part's FK {worst[4]:.1e} x reach, an error of {worst[3]:.2f} sigma"
    )
    for f in failures:
        print(f"FAIL {f}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

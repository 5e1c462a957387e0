"""`dhx check` on real URDFs and the visual meshes they ship with (PyPI `example-robot-data`).

For every serial arm below, `dhx check URDF -f json` compares each joint's URDF axis with the
axis its two bodies' meshes show. The outcome of every joint is pinned here, with the reason:

- "agrees": the meshes' axis is within 1e-3 rad and 0.5 mm of the URDF's (measured at the
  mating features), or within what the fit itself can tell (5 x its residual, over the
  feature radius for the angle) where the meshes are coarse or noisy;
- "no evidence": the two bodies share no coaxial circular edges (smooth-shaded housings
  whose only sharp edges are elsewhere, covers that hide the joint, a gripper's slide): the
  check says so and writes no axis, rather than guess one;
- "disagrees": the meshes and the URDF really differ; the offset measured is pinned to 0.1 mm;
- "ambiguous": the evidence cannot decide: a rival family nearly as strong, a deviation
  within the fit's own precision, or smooth housing surfaces alone that are off the axis;
- "misaligned": the two bodies' mating circles (equal radii, facing each other, touching) are
  not coaxial, so the visuals do not mate where the URDF turns them; the URDF axis's offset
  from the farther circle and the circles' distance from each other are pinned to 0.1 mm.

Then the tool is put to its purpose: in a copy of a URDF, one joint's axis is moved 2 mm
sideways (its origin shifted, the child link's geometry and the next joints' origins shifted
back, so every mesh stays where it was); `dhx check` must flag that joint, and only it, and
pass the original. `dhx axes --from-meshes` must write null axes for the joints without
evidence, which `dhx extract` must refuse by name. And each arm's chain meshes, written as
one GLB (a node per link, no URDF beside it), must give by `dhx axes` every joint the check
finds on the URDF, within the same limits, and no guessed axis where it finds no evidence.

    python tests/conformance/mesh_check.py path/to/dhx
"""

import json
import math
import pathlib
import struct
import subprocess
import sys
import sysconfig
import tempfile
import xml.etree.ElementTree as ET

ANGLE, OFFSET = 1e-3, 5e-4

# file under example-robot-data/robots, tip link or None, and the joints that are not
# "agrees": joint -> ("no evidence", why) | ("disagrees", offset in m, why)
SMOOTH = "smooth-shaded housings: no sharp circular edges shared by the two bodies"
ARMS = [
    ("ur_description/urdf/ur3_robot.urdf", "tool0", {
        "wrist_2_joint": ("disagrees", 1.945e-3, "the wrist_1/wrist_2 meshes' bearing is 1.95 mm off the URDF axis (all 8 features agree within 0.1 mm)"),
        "wrist_3_joint": ("disagrees", 2.224e-3, "the wrist_2/wrist_3 meshes' bearing is 2.22 mm off the URDF axis"),
    }),
    ("ur_description/urdf/ur5_robot.urdf", "tool0", {}),
    ("ur_description/urdf/ur10_robot.urdf", "tool0", {
        "shoulder_lift_joint": ("misaligned", 1.001e-3, 1.42e-3, "the shoulder's and upper arm's r75 bearing circles touch but are 1.42 mm apart across the axis"),
        "elbow_joint": ("disagrees", 1.252e-3, "the upper arm/forearm meshes' bearing is 1.25 mm off the URDF axis"),
        "wrist_1_joint": ("misaligned", 1.000e-3, 1.04e-3, "the forearm's and wrist 1's r45 circles touch but are 1.04 mm apart"),
        "wrist_3_joint": ("misaligned", 1.000e-3, 0.70e-3, "the wrist 2's and wrist 3's r45 circles touch but are 0.70 mm apart"),
    }),
    ("panda_description/urdf/panda.urdf", "panda_hand", {
        "panda_joint4": ("no evidence", SMOOTH),
    }),
    ("kinova_description/robots/kinova.urdf", "j2s6s200_end_effector", {}),
    ("xarm_description/urdf/xarm7.urdf", None, {}),
    ("z1_description/urdf/z1.urdf", None, {
        "joint5": ("ambiguous", "housing surfaces only, both bodies' tilted 17 mrad off the URDF axis: a shell need not be coaxial with its joint"),
    }),
    ("so_arm_description/urdf/so100.urdf", None, {
        "elbow_flex": ("no evidence", "the servo horns' circles are not shared by the two bodies"),
    }),
    ("baxter_description/urdf/baxter.urdf", "right_hand_link", {
        "right_w2": ("ambiguous", "8.3 mrad off, but its half arcs' 0.33 mm residual on r56 mm lets the fit tell no better than 30 mrad"),
    }),
    ("tiago_description/robots/tiago_no_hand.urdf", "wrist_ft_tool_link", {
        "torso_lift_joint": ("no evidence", "a prismatic lift shows no circles"),
        **{f"arm_{k}_joint": ("no evidence", SMOOTH) for k in (1, 3, 6)},
        "arm_4_joint": ("ambiguous", "housing surfaces only, 2.1 mrad off: they cannot refute the axis"),
    }),
]

# URDF copies with one joint moved 2 mm off meshes that show it by smooth housings alone:
# (file, tip, joint); the housings can neither confirm nor refute it, so the joint must be
# reported ambiguous at the offset moved, never agree
SHIFTED_HOUSINGS = [
    ("panda_description/urdf/panda.urdf", "panda_hand", "panda_joint6"),
    ("ur_description/urdf/ur10_robot.urdf", "tool0", "shoulder_pan_joint"),
]

# URDF copies with one joint moved 2 mm off the meshes: (file, tip, joint)
SHIFTED = [
    ("panda_description/urdf/panda.urdf", "panda_hand", "panda_joint3"),
    ("ur_description/urdf/ur5_robot.urdf", "tool0", "elbow_joint"),
    ("xarm_description/urdf/xarm7.urdf", None, "joint6"),
]


# joints the check finds on the URDF that the chain's meshes as one GLB do not give, pinned
# with the reason (a change either way fails, so the pin follows the engine)
GLB_MISSES: dict = {}
# joints the GLB gives a wrong axis for (over 0.1 rad off the URDF's), pinned likewise
GLB_WRONG: dict = {}


def robots_dir() -> pathlib.Path:
    prefix = pathlib.Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    return prefix / "share" / "example-robot-data" / "robots"


def check(dhx: str, urdf: pathlib.Path, tip):
    args = [dhx, "check", str(urdf), "-f", "json"] + (["--tip", tip] if tip else [])
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode not in (0, 4):
        raise RuntimeError(f"{' '.join(args)} exited {run.returncode}: {run.stderr}")
    report = json.loads(run.stdout)
    if (run.returncode == 4) == report["passed"]:
        raise RuntimeError(f"{urdf}: exit code {run.returncode} but passed={report['passed']}")
    return report


def within_precision(j) -> bool:
    return j["angle"] <= max(ANGLE, j["allowed_angle"]) and j["offset"] <= max(OFFSET, j["allowed_offset"])


def vec(text, default="0 0 0"):
    return [float(v) for v in (text or default).split()]


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    return [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]


def shifted_copy(src: pathlib.Path, joint: str, dest: pathlib.Path, amount=2e-3):
    """A copy of `src` in which `joint`'s axis moves `amount` sideways and every mesh stays."""
    tree = ET.parse(src)
    root = tree.getroot()
    j = next(e for e in root.findall("joint") if e.get("name") == joint)
    axis = vec(j.find("axis").get("xyz") if j.find("axis") is not None else None, "1 0 0")
    n = math.sqrt(sum(a * a for a in axis))
    axis = [a / n for a in axis]
    # a direction perpendicular to the axis, in the joint (= child link) frame
    helper = [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0]
    side = [axis[1] * helper[2] - axis[2] * helper[1], axis[2] * helper[0] - axis[0] * helper[2], axis[0] * helper[1] - axis[1] * helper[0]]
    n = math.sqrt(sum(a * a for a in side))
    delta = [amount * a / n for a in side]
    origin = j.find("origin")
    if origin is None:
        origin = ET.SubElement(j, "origin")
    rot = rpy_matrix(*vec(origin.get("rpy")))
    xyz = vec(origin.get("xyz"))
    # the joint frame moves by delta (its own axes): in the parent frame by rot · delta
    moved = [xyz[r] + sum(rot[r][c] * delta[c] for c in range(3)) for r in range(3)]
    origin.set("xyz", " ".join(repr(v) for v in moved))
    child = j.find("child").get("link")

    def back(element):
        o = element.find("origin")
        if o is None:
            o = ET.SubElement(element, "origin")
        p = vec(o.get("xyz"))
        o.set("xyz", " ".join(repr(p[k] - delta[k]) for k in range(3)))

    link = next(e for e in root.findall("link") if e.get("name") == child)
    for element in link.findall("visual") + link.findall("collision") + link.findall("inertial"):
        back(element)
    for k in root.findall("joint"):
        if k.find("parent").get("link") == child:
            back(k)
    tree.write(dest)


def check_shifted(dhx: str, src: pathlib.Path, tip, joint: str):
    """`dhx check` of a copy of `src` with `joint` moved 2 mm, written beside the original (so
    that its package:// meshes resolve the same way) and removed after."""
    dest = src.parent / f".dhx-shifted-{joint}-{src.name}"
    try:
        shifted_copy(src, joint, dest)
        return check(dhx, dest, tip)
    finally:
        dest.unlink(missing_ok=True)


def chain_glb(dhx: str, urdf: pathlib.Path, tip, report, out: pathlib.Path):
    """The arm's visual meshes as one GLB, a node per chain body at the home pose, as a CAD
    export would hold them (no URDF beside it): dhx's --gltf-out scene (the links in the chain
    base's frame, turned Z-up to Y-up), its DH frames and the links off the chain (fingers)
    left out, the links fixed together (the check's "a+b" bodies) one node of one mesh, the
    bodies in chain order. Returns each body of the check's chain: its name, or None where
    none of its links has visual geometry."""
    args = [dhx, "extract", str(urdf), "-q", "--gltf-out", str(out)] + (["--tip", tip] if tip else [])
    run = subprocess.run(args, capture_output=True, text=True)
    if run.returncode != 0:
        raise RuntimeError(f"{' '.join(args)} exited {run.returncode}: {run.stderr}")
    data = out.read_bytes()
    (length,) = struct.unpack("<I", data[12:16])
    doc, rest = json.loads(data[20 : 20 + length]), data[20 + length :]
    bodies = [report["joints"][0]["parent"]] + [j["child"] for j in report["joints"]]
    index = {n.get("name"): i for i, n in enumerate(doc["nodes"])}
    kept, nodes = [], []
    for body in bodies:
        links = [l for l in body.split("+") if l in index and "mesh" in doc["nodes"][index[l]]]
        if not links:
            kept.append(None)
            continue
        node = doc["nodes"][index[links[0]]]
        if len(links) > 1:
            # the vertices are in the base frame (no node transforms): one mesh of every
            # link's primitives
            prims = [p for l in links for p in doc["meshes"][doc["nodes"][index[l]]["mesh"]]["primitives"]]
            doc["meshes"].append({"primitives": prims})
            node["mesh"] = len(doc["meshes"]) - 1
        node["name"] = body
        kept.append(body)
        nodes.append(index[links[0]])
    root = next(n for n in doc["nodes"] if n.get("name", "").startswith("dhx: the source"))
    root["children"] = nodes
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    out.write_bytes(struct.pack("<III", 0x46546C67, 2, 20 + len(text) + len(rest)) + struct.pack("<II", len(text), 0x4E4F534A) + text + rest)
    return kept


def y_up(v):
    """A vector of the chain base's Z-up frame in the GLB's Y-up one."""
    return [v[0], v[2], -v[1]]


def glb_joints(dhx: str, urdf: pathlib.Path, tip, report, tmp: pathlib.Path):
    """`dhx axes` on the arm's chain GLB against `dhx check` on its URDF: every joint the check
    finds ("agrees") must be found from the meshes alone within the same limits, and a joint
    the check finds no evidence for must be written null (never guessed) or agree. Returns
    the failures and the counts: found as the check finds them, written null where the check
    has no evidence, pinned misses and wrong axes (`GLB_MISSES`, `GLB_WRONG`; a joint the
    check calls ambiguous, misaligned or disagreeing must not be given an axis over 0.1 rad
    off the URDF's), joints compared."""
    glb = tmp / (urdf.stem + ".glb")
    kept = chain_glb(dhx, urdf, tip, report, glb)
    run = subprocess.run([dhx, "axes", str(glb)], capture_output=True, text=True)
    if run.returncode != 0:
        return [f"{urdf.name} as one GLB: dhx axes exited {run.returncode}: {run.stderr.strip()[-300:]}"], (0, 0, 0, 0)
    axes = json.loads(run.stdout)["axes"]
    failures, found, compared, nulls, missed = [], 0, 0, 0, 0
    parts = [b for b in kept if b is not None]
    for i, j in enumerate(report["joints"]):
        if kept[i] is None or kept[i + 1] is None:
            continue
        if j["verdict"] not in ("agrees", "no evidence"):
            # not pinned on the URDF either way: the GLB's axis must not be a wrong one
            a = axes[parts.index(kept[i])]
            wrong = GLB_WRONG.get(urdf.name, {}).get(j["name"])
            if a["direction"] is not None:
                e, d = y_up(j["urdf_axis"]["direction"]), a["direction"]
                cos = abs(sum(x * y for x, y in zip(d, e))) / math.sqrt(sum(x * x for x in d) * sum(x * x for x in e))
                off = math.acos(min(1.0, cos)) > 0.1
                if off and not wrong:
                    failures.append(f"{urdf.name} as one GLB: {j['name']} ({j['verdict']} on the URDF) is given an axis {math.acos(min(1.0, cos)):.2f} rad off")
                elif off:
                    missed += 1
                    continue
            if wrong:
                failures.append(f"{urdf.name} as one GLB: {j['name']} is no longer wrong (pinned: {wrong}): update GLB_WRONG")
            continue
        compared += 1
        a = axes[parts.index(kept[i])]
        pinned = GLB_MISSES.get(urdf.name, {}).get(j["name"])
        if a["direction"] is None:
            if j["verdict"] == "agrees" and not pinned:
                failures.append(f"{urdf.name} as one GLB: {j['name']} ({kept[i]} -> {kept[i + 1]}) has no axis, where the check on the URDF finds it")
            elif pinned:
                missed += 1
            else:
                nulls += 1
            continue
        if pinned:
            failures.append(f"{urdf.name} as one GLB: {j['name']} is now found (pinned as missed: {pinned}): update GLB_MISSES")
            continue
        e = y_up(j["urdf_axis"]["direction"])
        q = y_up(j["urdf_axis"]["point"])
        d, p = a["direction"], a["point"]
        nd, ne = math.sqrt(sum(x * x for x in d)), math.sqrt(sum(x * x for x in e))
        cos = abs(sum(x * y for x, y in zip(d, e))) / (nd * ne)
        angle = math.acos(min(1.0, cos))
        off = [pi - qi for pi, qi in zip(p, q)]
        along = sum(o * x for o, x in zip(off, e)) / ne
        offset = math.sqrt(max(0.0, sum(o * o for o in off) - along * along))
        if angle <= max(ANGLE, j["allowed_angle"]) and offset <= max(OFFSET, j["allowed_offset"]):
            found += 1
        else:
            failures.append(f"{urdf.name} as one GLB: {j['name']} found {angle:.2e} rad and {offset * 1e3:.3f} mm off the URDF axis ({j['verdict']} on the URDF)")
    return failures, (found, nulls, missed, compared)


def main() -> int:
    dhx = sys.argv[1]
    robots = robots_dir()
    failures = []
    cases = 0
    for rel, tip, expected in ARMS:
        urdf = robots / rel
        report = check(dhx, urdf, tip)
        seen = set()
        for j in report["joints"]:
            cases += 1
            name, verdict = j["name"], j["verdict"]
            seen.add(name)
            want = expected.get(name, ("agrees",))
            if verdict != want[0]:
                failures.append(f"{rel} {name}: {verdict} (angle {j['angle']}, offset {j['offset']}), expected {want[0]}")
            elif verdict == "agrees" and not within_precision(j):
                failures.append(f"{rel} {name}: agrees but {j['angle']:.2e} rad, {j['offset']:.2e} m")
            elif verdict == "disagrees" and abs(j["offset"] - want[1]) > 1e-4:
                failures.append(f"{rel} {name}: disagrees by {j['offset']:.4e} m, pinned at {want[1]:.4e}")
            elif verdict == "misaligned" and (abs(j["offset"] - want[1]) > 1e-4 or abs(j["split"]["offset"] - want[2]) > 1e-4):
                failures.append(f"{rel} {name}: misaligned by {j['offset']:.4e} m (circles {j['split']['offset']:.4e} m apart), pinned at {want[1]:.4e} ({want[2]:.4e})")
            elif verdict == "no evidence" and (j["mesh_axis"] is not None or j["features"] or j["split"]):
                failures.append(f"{rel} {name}: no evidence, yet an axis or features are reported")
        missing = set(expected) - seen
        if missing:
            failures.append(f"{rel}: expected joints not in the chain: {sorted(missing)}")
        agree = sum(j["verdict"] == "agrees" for j in report["joints"])
        worst = max((j["offset"] for j in report["joints"] if j["verdict"] == "agrees"), default=0.0)
        print(f"  {rel} ({tip or 'default tip'}): {agree}/{len(report['joints'])} joints agree, worst offset {worst * 1e3:.3f} mm")

    with tempfile.TemporaryDirectory() as tmp:
        for rel, tip, joint in SHIFTED:
            src = robots / rel
            report = check_shifted(dhx, src, tip, joint)
            cases += 1
            flagged = [j["name"] for j in report["joints"] if j["verdict"] == "disagrees"]
            original = [j["name"] for j in check(dhx, src, tip)["joints"] if j["verdict"] == "disagrees"]
            if flagged != original + [joint] and sorted(flagged) != sorted(original + [joint]):
                failures.append(f"shifted {joint} in {rel}: flagged {flagged}, expected {original + [joint]}")
            moved = next(j for j in report["joints"] if j["name"] == joint)
            print(f"  {rel} with {joint} moved 2 mm: flagged {flagged} (offset {moved['offset'] * 1e3:.3f} mm)")

        for rel, tip, joint in SHIFTED_HOUSINGS:
            report = check_shifted(dhx, robots / rel, tip, joint)
            cases += 1
            moved = next(j for j in report["joints"] if j["name"] == joint)
            if moved["verdict"] != "ambiguous" or abs(moved["offset"] - 2e-3) > 1e-4:
                failures.append(f"shifted {joint} in {rel} (housings only): {moved['verdict']} at {moved['offset']}")
            print(f"  {rel} with {joint} moved 2 mm (housings only): {moved['verdict']} (offset {moved['offset'] * 1e3:.3f} mm)")

        # the same meshes as one GLB, no URDF beside them
        for rel, tip, _ in ARMS:
            urdf = robots / rel
            fails, (found, nulls, missed, compared) = glb_joints(dhx, urdf, tip, check(dhx, urdf, tip), pathlib.Path(tmp))
            cases += 1
            failures += fails
            print(
                f"  {rel} as one GLB of its chain's meshes: of {compared} joints, {found} found as the check finds them, "
                f"{nulls} without evidence written null, {missed} pinned misses or wrong axes" + (f", {len(fails)} failed" if fails else "")
            )

        # null axes for the joints without evidence, refused by name
        axes = pathlib.Path(tmp) / "panda.axes.json"
        run = subprocess.run([dhx, "axes", str(robots / "panda_description/urdf/panda.urdf"), "--tip", "panda_hand", "--from-meshes", "-o", str(axes)], capture_output=True, text=True)
        cases += 1
        doc = json.loads(axes.read_text())
        nulls = [a["name"] for a in doc["axes"] if a["direction"] is None]
        if run.returncode != 0 or nulls != ["panda_joint4"] or any(a["evidence"] != 0 for a in doc["axes"] if a["direction"] is None):
            failures.append(f"dhx axes --from-meshes panda: exit {run.returncode}, null axes {nulls}")
        ext = subprocess.run([dhx, "extract", str(axes)], capture_output=True, text=True)
        if ext.returncode != 3 or "panda_joint4" not in ext.stderr:
            failures.append(f"dhx extract on null axes: exit {ext.returncode}: {ext.stderr}")

    for f in failures:
        print("FAIL", f)
    print(f"mesh check: {cases - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

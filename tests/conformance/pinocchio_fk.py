"""Conformance of dhx on real URDFs nobody here wrote, checked by independent implementations.

For every serial chain below (the arms, and a few legs, that the PyPI package
`example-robot-data` ships), run `dhx extract URDF --format json` and compare the DH table's
forward kinematics with Pinocchio's at seeded random joint positions within the joints'
limits; then run the `--format python` output as written and compare the Robotics Toolbox
for Python's `fkine` with Pinocchio too. Everything must agree within 1e-9 m and 1e-9 rad.

    python tests/conformance/pinocchio_fk.py path/to/dhx
"""

import json
import math
import pathlib
import subprocess
import sys
import sysconfig

import numpy as np
import pinocchio as pin

from dh_fk import dh_fk, errors

TOL = 1e-9
SAMPLES = 50

# (file under example-robot-data/robots, base link or None, tip link or None)
CHAINS = [
    ("ur_description/urdf/ur3_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur5_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur10_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur3_joint_limited_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur5_joint_limited_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur10_joint_limited_robot.urdf", None, "tool0"),
    ("ur_description/urdf/ur5_gripper.urdf", None, "tool0"),
    # UR's `base` frame, a fixed child of `base_link`: the chain goes up to base_link first
    ("ur_description/urdf/ur3_robot.urdf", "base", "tool0"),
    ("ur_description/urdf/ur5_robot.urdf", "base", "tool0"),
    ("ur_description/urdf/ur10_robot.urdf", "base", "tool0"),
    ("panda_description/urdf/panda.urdf", None, "panda_hand_tcp"),
    ("panda_description/urdf/panda.urdf", None, "panda_leftfinger"),
    ("panda_description/urdf/panda_collision.urdf", None, "panda_hand_tcp"),
    ("kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector"),
    ("xarm_description/urdf/xarm7.urdf", None, None),
    ("z1_description/urdf/z1.urdf", None, None),
    ("so_arm_description/urdf/so100.urdf", None, None),
    ("so_arm_description/urdf/so101.urdf", None, None),
    ("talos_data/robots/talos_left_arm.urdf", None, None),
    ("tiago_description/robots/tiago_no_hand.urdf", None, "wrist_ft_tool_link"),
    ("baxter_description/urdf/baxter.urdf", None, "right_hand_link"),
    ("baxter_description/urdf/baxter.urdf", None, "left_hand_link"),
    ("b1_description/urdf/b1-z1.urdf", None, None),
    ("anymal_b_simple_description/robots/anymal-kinova.urdf", None, "j2s6s200_end_effector"),
    ("hextilt_description/urdf/hextilt_flying_arm_5.urdf", None, None),
    ("borinot_description/urdf/borinot_flying_arm_2.urdf", None, None),
    ("double_pendulum_description/urdf/double_pendulum.urdf", None, None),
    ("double_pendulum_description/urdf/double_pendulum_continuous.urdf", None, None),
    ("asr_twodof_description/urdf/TwoDofs.urdf", None, None),
    ("finger_edu_description/robots/finger_edu.urdf", None, None),
    ("solo_description/robots/solo12.urdf", None, "FL_FOOT"),
    ("anymal_c_simple_description/urdf/anymal.urdf", None, "LF_FOOT"),
    ("go2_description/urdf/go2.urdf", None, "FL_foot"),
    # URDFs whose visual geometry urdf-rs cannot read (a <texture/> without a file)
    ("icub_description/robots/icub.urdf", None, "r_hand"),
    ("icub_description/robots/icub_reduced.urdf", None, "l_hand"),
    ("romeo_description/urdf/romeo_laas_small.urdf", None, "r_gripper"),
    # dhx's own bundled robots, checked by the same independent implementations
    ("repo:assets/robots/puma560.urdf", None, None),
    ("repo:assets/robots/kuka_kr5_arc.urdf", None, None),
    ("repo:assets/robots/ur5.urdf", None, None),
    ("repo:assets/robots/ur5_gripper.urdf", None, "finger_left"),
    ("repo:assets/robots/scara.urdf", None, None),
    ("repo:assets/robots/tilted.urdf", None, None),
    ("repo:assets/robots/rounded.urdf", None, None),
    ("repo:assets/robots/iiwa14.urdf", None, None),
    # masses, and a base turned against the root: gravity in the base frame is not -Z
    ("repo:assets/robots/tilted_masses.urdf", "base", "tool"),
    ("repo:assets/robots/tilted_masses.urdf", None, "tool"),
]

# With no --base and no --tip, the chain dhx chooses for every arm (pinned: base, tip).
DEFAULT_CHAINS = [
    ("ur_description/urdf/ur3_robot.urdf", "world", "tool0"),
    ("ur_description/urdf/ur5_robot.urdf", "world", "tool0"),
    ("ur_description/urdf/ur10_robot.urdf", "world", "tool0"),
    ("ur_description/urdf/ur5_gripper.urdf", "world", "tool0"),
    ("panda_description/urdf/panda.urdf", "panda_link0", "panda_hand_tcp"),
    ("kinova_description/robots/kinova.urdf", "base", "j2s6s200_end_effector"),
    ("xarm_description/urdf/xarm7.urdf", "world", "link_eef"),
    ("z1_description/urdf/z1.urdf", "world", "gripperMover"),
    ("so_arm_description/urdf/so100.urdf", "base", "jaw"),
    ("so_arm_description/urdf/so101.urdf", "base_link", "moving_jaw_so101_v1_link"),
    ("talos_data/robots/talos_left_arm.urdf", "arm_left_1_link", "gripper_left_motor_double_link"),
    ("tiago_description/robots/tiago_no_hand.urdf", "base_footprint", "wrist_ft_tool_link"),
    ("b1_description/urdf/b1-z1.urdf", "base", "gripperMover"),
]

# UR's published table (assets/published-dh.json) from UR's own URDF, base to tool0
PUBLISHED = [("ur_description/urdf/ur5_robot.urdf", "base", "tool0", "ur5")]

REPO = pathlib.Path(__file__).resolve().parents[2]


def robots_dir():
    for base in {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}:
        d = pathlib.Path(base) / "cmeel.prefix/share/example-robot-data/robots"
        if d.is_dir():
            return d
    sys.exit("example-robot-data is not installed (pip install example-robot-data)")


def to_config(model, names, q):
    """Pinocchio's configuration of joint values `q` of joints `names` (others neutral)."""
    full = pin.neutral(model)
    for name, qi in zip(names, q):
        j = model.joints[model.getJointId(name)]
        if j.nq == 1:
            full[j.idx_q] = qi
        elif j.nq == 2:  # continuous joints are (cos, sin)
            full[j.idx_q], full[j.idx_q + 1] = math.cos(qi), math.sin(qi)
        else:
            raise ValueError(f"joint {name} has nq = {j.nq}")
    return full


def pin_fk(model, data, names, base, tip, q):
    pin.framesForwardKinematics(model, data, to_config(model, names, q))
    rel = data.oMf[model.getFrameId(base)].inverse() * data.oMf[model.getFrameId(tip)]
    return rel.homogeneous


def samples(doc, rng):
    out = [np.zeros(len(doc["joints"]))]
    for _ in range(SAMPLES):
        q = []
        for j in doc["joints"]:
            lo, hi = j.get("limits", [-math.pi, math.pi])
            q.append(rng.uniform(lo, hi))
        out.append(np.array(q))
    return out


def run_dhx(dhx, path, base, tip, fmt, extra=()):
    cmd = [dhx, "extract", str(path), "--format", fmt, *extra]
    if base:
        cmd += ["--base", base]
    if tip:
        cmd += ["--tip", tip]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"dhx exited {r.returncode}: {r.stderr.strip()}")
    return r.stdout


def check(dhx, root, rel, base, tip, convention):
    path = REPO / rel[5:] if rel.startswith("repo:") else root / rel
    # rounded.urdf as written (its 1.5708s, exactly): by default dhx takes its axes 2 and 3
    # as parallel to the file's precision, which tests/urdf.rs checks
    exact = ["--angular-tol", "1e-9"] if rel.endswith("rounded.urdf") else []
    doc = json.loads(run_dhx(dhx, path, base, tip, "json", ["--convention", convention, *exact]))
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    # the base is the URDF's root link unless given: Pinocchio's first body frame
    base_link = base if base is not None else model.frames[1].name
    tip_link = doc["chain"]["tip"]
    if tip is not None and tip_link != tip:
        raise RuntimeError(f"dhx chose tip {tip_link!r}, not {tip!r}")
    names = [j["name"] for j in doc["joints"]]
    rng = np.random.default_rng(20121)
    worst_p = worst_r = 0.0
    qs = samples(doc, rng)
    for q in qs:
        p, r = errors(dh_fk(doc, q), pin_fk(model, data, names, base_link, tip_link, q))
        worst_p, worst_r = max(worst_p, p), max(worst_r, r)
    code = run_dhx(dhx, path, base, tip, "python", ["--convention", convention, *exact])
    scope = {}
    exec(compile(code, f"{rel}.py", "exec"), scope)
    robot = scope["robot"]
    rtb_p = rtb_r = 0.0
    for q in qs:
        p, r = errors(robot.fkine(q).A, pin_fk(model, data, names, base_link, tip_link, q))
        rtb_p, rtb_r = max(rtb_p, p), max(rtb_r, r)
    ok = max(worst_p, worst_r, rtb_p, rtb_r) <= TOL
    return ok, f"{len(names)} joints to {tip_link}: dhx {worst_p:.1e} m {worst_r:.1e} rad; toolbox {rtb_p:.1e} m {rtb_r:.1e} rad", doc


def published_rows(name):
    doc = json.loads((REPO / "assets/published-dh.json").read_text())
    return next(r for r in doc["robots"] if r["name"] == name)["joints"]


def fold(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def main():
    dhx = sys.argv[1] if len(sys.argv) > 1 else "target/release/dhx"
    root = robots_dir()
    passed = failed = 0
    for rel, base, tip in CHAINS:
        for convention in ("standard", "modified"):
            label = f"{rel} [{tip or 'default tip'}, {convention}]"
            try:
                ok, what, _ = check(dhx, root, rel, base, tip, convention)
            except Exception as e:  # a failure of one robot never stops the rest
                ok, what = False, f"{type(e).__name__}: {e}"
            print(f"{'ok  ' if ok else 'FAIL'} {label}: {what}")
            passed += ok
            failed += not ok
    for rel, base, tip in DEFAULT_CHAINS:
        label = f"{rel} [no --base, no --tip]"
        try:
            ok, what, doc = check(dhx, root, rel, None, None, "standard")
            chose = (doc["chain"]["base"], doc["chain"]["tip"])
            if chose != (base, tip):
                ok, what = False, f"chose {chose[0]} -> {chose[1]}, pinned {base} -> {tip}"
            elif not doc["verification"]["passed"]:
                ok, what = False, "the table did not verify"
        except Exception as e:
            ok, what = False, f"{type(e).__name__}: {e}"
        print(f"{'ok  ' if ok else 'FAIL'} {label}: {what}")
        passed += ok
        failed += not ok
    for rel, base, tip, name in PUBLISHED:
        label = f"{rel} [{base} -> {tip}] against the published {name} table"
        try:
            _, _, doc = check(dhx, root, rel, base, tip, "standard")
            worst = max(
                max(abs(j["d"] - w["d"]), abs(j["a"] - w["a"]),
                    abs(fold(j["alpha"] - w["alpha"])), abs(fold(j["theta"] - w["theta"])))
                for j, w in zip(doc["joints"], published_rows(name), strict=True)
            )
            ok, what = worst <= TOL, f"largest difference {worst:.1e}"
        except Exception as e:
            ok, what = False, f"{type(e).__name__}: {e}"
        print(f"{'ok  ' if ok else 'FAIL'} {label}: {what}")
        passed += ok
        failed += not ok
    print(f"conformance: {passed} passed, {failed} failed")
    sys.exit(0 if failed == 0 else 1)


if __name__ == "__main__":
    main()

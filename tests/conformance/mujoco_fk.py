"""Conformance of dhx on MuJoCo models nobody here wrote, checked by MuJoCo itself.

For every chain below, in the MJCF models the PyPI packages `robosuite` (its robot arms) and
`dm-control` (its control suite) ship, run `dhx extract MODEL --format json` in both
conventions and compare the DH table's forward kinematics with MuJoCo's (`mj_kinematics`,
the tip body's `xpos` and `xmat`) at seeded random joint positions within the joints'
ranges. Everything must agree within 1e-9 m and 1e-9 rad. For models whose masses dhx reads
(every body with an `<inertial>`: robosuite's arms), the `--format python` model's `rne` and
`inertia` are compared with MuJoCo's `mj_rne` and mass matrix, and the `--format urdf` file
in Pinocchio (RNEA, CRBA, tip pose, position limits) with MuJoCo too: within 1e-9 relative
to the largest torque or inertia over the samples.

    pip install mujoco numpy
    pip install --no-deps -r tests/conformance/mjcf-models.txt
    python tests/conformance/mujoco_fk.py path/to/dhx
"""

import json
import math
import pathlib
import subprocess
import sys
import sysconfig

import mujoco
import numpy as np

from dh_fk import dh_fk, errors

TOL = 1e-9
SAMPLES = 50

ROBOSUITE = "robosuite/models/assets/robots"
SUITE = "dm_control/suite"

# (model under site-packages, tip body or None); the base is always the world
CHAINS = [
    (f"{ROBOSUITE}/panda/robot.xml", None),
    (f"{ROBOSUITE}/iiwa/robot.xml", None),
    (f"{ROBOSUITE}/ur5e/robot.xml", None),
    (f"{ROBOSUITE}/sawyer/robot.xml", None),
    (f"{ROBOSUITE}/jaco/robot.xml", None),
    (f"{ROBOSUITE}/kinova3/robot.xml", None),
    (f"{ROBOSUITE}/xarm7/robot.xml", None),
    (f"{ROBOSUITE}/baxter/robot.xml", "right_hand"),
    (f"{ROBOSUITE}/baxter/robot.xml", "left_hand"),
    (f"{SUITE}/manipulator.xml", None),
    (f"{SUITE}/reacher.xml", None),
    (f"{SUITE}/acrobot.xml", None),
    (f"{SUITE}/pendulum.xml", None),
    (f"{SUITE}/cartpole.xml", None),
    (f"{SUITE}/finger.xml", None),
    (f"{SUITE}/point_mass.xml", None),
    (f"{SUITE}/hopper.xml", None),
    (f"{SUITE}/swimmer.xml", None),
    (f"{SUITE}/cheetah.xml", "ffoot"),
    (f"{SUITE}/walker.xml", "left_foot"),
]

# With no --tip, the tip dhx chooses for each arm (pinned)
DEFAULT_TIPS = {
    f"{ROBOSUITE}/panda/robot.xml": "right_hand",
    f"{ROBOSUITE}/iiwa/robot.xml": "right_hand",
    f"{ROBOSUITE}/ur5e/robot.xml": "right_hand",
    f"{ROBOSUITE}/xarm7/robot.xml": "right_hand",
}


def site_packages():
    for base in {sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]}:
        if (pathlib.Path(base) / ROBOSUITE).is_dir():
            return pathlib.Path(base)
    sys.exit("robosuite's models are not installed (pip install --no-deps -r tests/conformance/mjcf-models.txt)")


def run_dhx(dhx, path, tip, convention):
    cmd = [dhx, "extract", str(path), "--format", "json", "--convention", convention]
    if tip:
        cmd += ["--tip", tip]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"dhx exited {r.returncode}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def mujoco_fk(model, data, names, tip, q):
    data.qpos[:] = model.qpos0
    for name, qi in zip(names, q):
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if j < 0:
            raise ValueError(f"MuJoCo has no joint {name!r}")
        data.qpos[model.jnt_qposadr[j]] = qi
    mujoco.mj_kinematics(model, data)
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, tip)
    if b < 0:
        raise ValueError(f"MuJoCo has no body {tip!r}")
    t = np.eye(4)
    t[:3, :3] = data.xmat[b].reshape(3, 3)
    t[:3, 3] = data.xpos[b]
    return t


def samples(doc, rng):
    out = [np.zeros(len(doc["joints"]))]
    for _ in range(SAMPLES):
        q = []
        for j in doc["joints"]:
            span = math.pi if j["type"] == "revolute" else 0.5
            lo, hi = j.get("limits", [-span, span])
            q.append(rng.uniform(lo, hi))
        out.append(np.array(q))
    return out


def check(dhx, root, rel, tip, convention):
    path = root / rel
    doc = run_dhx(dhx, path, tip, convention)
    chain = doc["chain"]
    if chain["base"] != "world":
        raise RuntimeError(f"the chain starts at {chain['base']!r}, not the world")
    want = tip or DEFAULT_TIPS.get(rel)
    if want and chain["tip"] != want:
        raise RuntimeError(f"dhx chose tip {chain['tip']!r}, expected {want!r}")
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    names = [j["name"] for j in doc["joints"]]
    rng = np.random.default_rng(20261216)
    worst_p = worst_r = 0.0
    for q in samples(doc, rng):
        dp, dr = errors(dh_fk(doc, q), mujoco_fk(model, data, names, chain["tip"], q))
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
    ok = worst_p < TOL and worst_r < TOL
    text = f"{len(names)} joints to {chain['tip']}: {worst_p:.1e} m {worst_r:.1e} rad"
    if any("inertial" in j for j in doc["joints"]):
        dyn_ok, dyn = dynamics(dhx, path, tip, convention, doc, model, data, names)
        ok, text = ok and dyn_ok, f"{text}; {dyn}"
    return ok, text


def mujoco_state(model, data, names, q, v):
    """MuJoCo's state with the chain's joints at q, v and every other hinge or slide held at
    0, as dhx holds them (free and ball joints at their qpos0)."""
    data.qpos[:] = model.qpos0
    data.qvel[:] = 0.0
    for j in range(model.njnt):
        # numpy's int against the enum: compared as ints (`in` would never match)
        if int(model.jnt_type[j]) in (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE)):
            data.qpos[model.jnt_qposadr[j]] = 0.0
    dofs = []
    for name, qi, vi in zip(names, q, v):
        j = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        data.qpos[model.jnt_qposadr[j]] = qi
        data.qvel[model.jnt_dofadr[j]] = vi
        dofs.append(model.jnt_dofadr[j])
    mujoco.mj_forward(model, data)
    return dofs


def mujoco_dynamics(model, data, names, q, v, a):
    """The chain's dofs, `mj_rne`'s torques (M qacc + bias, gravity included) and the full mass
    matrix (armature included) at positions q, speeds v and accelerations a."""
    dofs = mujoco_state(model, data, names, q, v)
    data.qacc[:] = 0.0
    data.qacc[dofs] = a
    tau = np.zeros(model.nv)
    mujoco.mj_rne(model, data, 1, tau)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    return dofs, tau, full


def worst_relative(pairs):
    """The largest difference over the samples, relative to the largest reference value."""
    return max(np.abs(g - w).max() for w, g in pairs) / max(max(np.abs(w).max() for w, _ in pairs), 1e-300)


def dynamics(dhx, path, tip, convention, doc, model, data, names):
    """The `--format python` model's `rne` and `inertia` against MuJoCo's `mj_rne` (plus the
    joints' armature, damping and friction loss, which the toolbox's rne includes) and its
    mass matrix (armature included), relative to the largest magnitude over the samples."""
    cmd = [dhx, "extract", str(path), "--format", "python", "--convention", convention]
    if tip:
        cmd += ["--tip", tip]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    scope = {}
    exec(compile(r.stdout, f"{path.name}.py", "exec"), scope)
    robot = scope["robot"]
    rng = np.random.default_rng(7)
    taus, masses = [], []
    for q in samples(doc, rng)[:21]:
        v, a = rng.uniform(-1, 1, len(q)), rng.uniform(-5, 5, len(q))
        dofs, tau, full = mujoco_dynamics(model, data, names, q, v, a)
        # the toolbox adds the joints' armature (its Jm) and damping and friction (B, Tc),
        # which mj_rne leaves out: the same terms from MuJoCo's own model
        extra = (model.dof_armature[dofs] * a + model.dof_damping[dofs] * v
                 + model.dof_frictionloss[dofs] * np.sign(v))
        taus.append((tau[dofs] + extra, np.asarray(robot.rne(q, v, a), dtype=float)))
        masses.append((full[np.ix_(dofs, dofs)], np.asarray(robot.inertia(q), dtype=float)))
    t, m = worst_relative(taus), worst_relative(masses)
    u, c, fk, lim = written_urdf(dhx, path, tip, convention, doc, model, data, names)
    ok = max(t, m, u, c, fk, lim) <= TOL
    return bool(ok), (
        f"toolbox rne {t:.1e}, inertia {m:.1e}; written URDF in Pinocchio: rnea {u:.1e}, "
        f"crba {c:.1e}, fk {fk:.1e}, limits {lim:.1e}"
    )


def written_urdf(dhx, path, tip, convention, doc, model, data, names):
    """`--format urdf` in Pinocchio against MuJoCo: RNEA against `mj_rne`, CRBA against the
    mass matrix less the armature (URDF has none), the tip's pose, the position limits."""
    import os
    import tempfile

    import pinocchio as pin

    cmd = [dhx, "extract", str(path), "--format", "urdf", "--convention", convention, "-q"]
    if tip:
        cmd += ["--tip", tip]
    text = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(text)
    try:
        pm = pin.buildModelFromUrdf(f.name)
    finally:
        os.unlink(f.name)
    pd = pm.createData()
    tip_frame = pm.getFrameId(doc["chain"]["tip"], pin.BODY)
    joints = [pm.joints[pm.getJointId(n)] for n in names]
    rng = np.random.default_rng(11)
    taus, masses, fk = [], [], 0.0
    for q in samples(doc, rng)[:21]:
        v, a = rng.uniform(-1, 1, len(q)), rng.uniform(-5, 5, len(q))
        dofs, tau, full = mujoco_dynamics(model, data, names, q, v, a)
        full -= np.diag(model.dof_armature)
        cfg = pin.neutral(pm)
        for j, qi in zip(joints, q):
            if j.nq == 2:
                cfg[j.idx_q], cfg[j.idx_q + 1] = math.cos(qi), math.sin(qi)
            else:
                cfg[j.idx_q] = qi
        iv = [j.idx_v for j in joints]
        vv, aa = np.zeros(pm.nv), np.zeros(pm.nv)
        vv[iv], aa[iv] = v, a
        taus.append((tau[dofs], pin.rnea(pm, pd, cfg, vv, aa)[iv]))
        mm = pin.crba(pm, pd, cfg)
        mm = np.triu(mm) + np.triu(mm, 1).T
        masses.append((full[np.ix_(dofs, dofs)], mm[np.ix_(iv, iv)]))
        pin.framesForwardKinematics(pm, pd, cfg)
        got = pd.oMf[tip_frame].homogeneous
        dp, dr = errors(got, mujoco_fk(model, data, names, doc["chain"]["tip"], q))
        fk = max(fk, dp, dr)
    lim = 0.0
    for n, j in zip(names, joints):
        mj = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, n)
        if model.jnt_limited[mj] and j.nq == 1:
            lo, hi = model.jnt_range[mj]
            lim = max(lim, abs(pm.lowerPositionLimit[j.idx_q] - lo), abs(pm.upperPositionLimit[j.idx_q] - hi))
    return worst_relative(taus), worst_relative(masses), fk, lim



def main():
    dhx = sys.argv[1]
    root = site_packages()
    passed = failed = 0
    for rel, tip in CHAINS:
        for convention in ("standard", "modified"):
            label = f"{rel} [{convention}{', tip ' + tip if tip else ''}]"
            try:
                ok, text = check(dhx, root, rel, tip, convention)
            except Exception as e:  # noqa: BLE001 - every failure is reported, then counted
                ok, text = False, f"{type(e).__name__}: {e}"
            print(f"{'ok  ' if ok else 'FAIL'} {label}: {text}")
            passed += ok
            failed += not ok
    print(f"MuJoCo conformance (mujoco {mujoco.__version__}): {passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

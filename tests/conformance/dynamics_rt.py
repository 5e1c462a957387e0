"""Dynamics round trips of dhx's outputs, checked by independent implementations.

For every chain of the URDF conformance set (`pinocchio_fk.CHAINS`) whose links have masses,
in both conventions:

- the source URDF in Pinocchio, every joint outside the chain held at zero, is the
  reference;
- `dhx extract --format urdf` is loaded in Pinocchio: the tip's forward kinematics, the joint
  limits (position, effort, velocity), damping and friction, RNEA torques and the CRBA mass
  matrix must equal the reference's;
- `dhx extract --format python` is run as written: the Robotics Toolbox's `fkine`, `rne` and
  `inertia` must equal the reference's (its `rne` with the joints' damping and Coulomb
  friction, which Pinocchio's RNEA leaves out, added to Pinocchio's).

Torques and inertias are compared relative to the largest magnitude of the reference over
the samples (N m and kg m² have no scale of their own): within 1e-9. Positions within 1e-9 m
per metre of reach, angles within 1e-9 rad. Both outputs are taken as written: gravity is
the source root's -Z, which the URDF keeps (the root stays above the base) and the Python
model sets in the base link's frame.

    python tests/conformance/dynamics_rt.py path/to/dhx
"""

import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import pinocchio as pin

from dh_fk import errors
from pinocchio_fk import CHAINS, REPO, robots_dir, run_dhx, to_config

TOL = 1e-9
SAMPLES = 20


def velocity_index(model, names):
    return [model.joints[model.getJointId(n)].idx_v for n in names]


class Side:
    """One Pinocchio model of the chain: its FK, limits, RNEA and CRBA in dhx's joint order."""

    def __init__(self, model, names, base, tip):
        self.model, self.data, self.names = model, model.createData(), names
        self.base, self.tip = model.getFrameId(base, pin.BODY), model.getFrameId(tip, pin.BODY)
        self.iv = velocity_index(model, names)

    def fk(self, q):
        cfg = to_config(self.model, self.names, q)
        pin.framesForwardKinematics(self.model, self.data, cfg)
        return (self.data.oMf[self.base].inverse() * self.data.oMf[self.tip]).homogeneous

    def rnea(self, q, v, a):
        cfg = to_config(self.model, self.names, q)
        vv, aa = np.zeros(self.model.nv), np.zeros(self.model.nv)
        vv[self.iv], aa[self.iv] = v, a
        return pin.rnea(self.model, self.data, cfg, vv, aa)[self.iv]

    def crba(self, q):
        cfg = to_config(self.model, self.names, q)
        m = pin.crba(self.model, self.data, cfg)
        m = np.triu(m) + np.triu(m, 1).T
        return m[np.ix_(self.iv, self.iv)]

    def limits(self):
        out = []
        for n in self.names:
            j = self.model.joints[self.model.getJointId(n)]
            lo = hi = None
            if j.nq == 1:
                lo, hi = self.model.lowerPositionLimit[j.idx_q], self.model.upperPositionLimit[j.idx_q]
            out.append((lo, hi, self.model.effortLimit[j.idx_v], self.model.velocityLimit[j.idx_v],
                        self.model.damping[j.idx_v], self.model.friction[j.idx_v]))
        return out

    def resistance(self, v):
        """The joints' damping and Coulomb friction torques at speeds `v` (URDF `<dynamics>`,
        which RNEA leaves out and the toolbox's rne adds)."""
        return self.model.damping[self.iv] * v + self.model.friction[self.iv] * np.sign(v)


def reference(path, names, base, tip):
    """The source in Pinocchio, every joint outside the chain held at zero: the chain's rows
    and columns of RNEA and CRBA with the others at zero position, speed and acceleration,
    which are a reduced model's (`buildReducedModel`, which refuses some of these URDFs)."""
    model = pin.buildModelFromUrdf(str(path))
    side = Side(model, names, base, tip)
    # gravity in the chain's base link: the base is still relative to the root
    pin.framesForwardKinematics(model, side.data, pin.neutral(model))
    rotation = side.data.oMf[side.base].rotation
    return side, rotation.T @ model.gravity.linear


def states(doc, rng):
    for k in range(SAMPLES + 1):
        q, v, a = [], [], []
        for j in doc["joints"]:
            lo, hi = j.get("limits", [-math.pi, math.pi])
            vmax = j.get("velocity") or 1.0
            q.append(0.0 if k == 0 else rng.uniform(lo, hi))
            v.append(0.0 if k == 0 else rng.uniform(-vmax, vmax))
            a.append(0.0 if k == 0 else rng.uniform(-5.0, 5.0))
        yield np.array(q), np.array(v), np.array(a)


def worst_relative(pairs):
    scale = max(max(np.abs(ref).max() for ref, _ in pairs), 1e-300)
    return max(np.abs(got - ref).max() for ref, got in pairs) / scale


def check(dhx, path, base, tip, convention):
    doc = json.loads(run_dhx(dhx, path, base, tip, "json", ["--convention", convention]))
    names = [j["name"] for j in doc["joints"]]
    base_link, tip_link = doc["chain"]["base"], doc["chain"]["tip"]
    ref, gravity = reference(path, names, base_link, tip_link)
    # the mass the chain moves: every body below its first joint
    first = ref.model.getJointId(names[0])
    chain_mass = sum(
        ref.model.inertias[i].mass
        for i in range(1, ref.model.njoints)
        if first in ref.model.supports[i]
    )
    carried = [j.get("inertial") is not None for j in doc["joints"]]
    if chain_mass == 0.0:
        if any(carried):
            return False, "dhx gives masses the source does not have"
        return None, "no masses in the chain"
    if not all(carried):
        return False, f"masses {chain_mass} kg in the source, inertials missing in dhx's document"
    urdf = run_dhx(dhx, path, base, tip, "urdf", ["--convention", convention])
    with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
        f.write(urdf)
    try:
        written = Side(pin.buildModelFromUrdf(f.name), names, base_link, tip_link)
    finally:
        os.unlink(f.name)
    scope = {}
    exec(compile(run_dhx(dhx, path, base, tip, "python", ["--convention", convention]), "robot.py", "exec"), scope)
    robot = scope["robot"]
    # both outputs as written: the URDF keeps the source's root above the base, the Python
    # model sets gravity in the base frame
    if np.abs(np.asarray(robot.gravity) - gravity).max() > 1e-12:
        return False, f"the toolbox model's gravity {robot.gravity} is not the source's {gravity}"
    reach = max(1.0, sum(abs(j["a"]) + abs(j["d"]) for j in doc["joints"]))
    fk = [0.0, 0.0]
    tau_u, tau_r, m_u, m_r = [], [], [], []
    rng = np.random.default_rng(1987)
    for q, v, a in states(doc, rng):
        target = ref.fk(q)
        for got in (written.fk(q), robot.fkine(q).A):
            p, r = errors(got, target)
            fk = [max(fk[0], p / reach), max(fk[1], r)]
        tau, mass = ref.rnea(q, v, a), ref.crba(q)
        tau_u.append((tau, written.rnea(q, v, a)))
        m_u.append((mass, written.crba(q)))
        tau_r.append((tau + ref.resistance(v), np.asarray(robot.rne(q, v, a), dtype=float)))
        m_r.append((mass, np.asarray(robot.inertia(q), dtype=float)))
    limits = 0.0
    ignored = 0
    for (lo, hi, e, vel, b, c), (lo2, hi2, e2, vel2, b2, c2) in zip(ref.limits(), written.limits()):
        pairs = [(e, e2), (vel, vel2), (b, b2), (c, c2)]
        if lo is not None and lo2 is None and not lo < hi:
            # a range that is none (lower = upper): dhx takes the joint as unlimited and says so
            ignored += 1
            if not any("is no range" in w for w in doc["warnings"]):
                return False, "a degenerate range was dropped without a warning"
        elif lo is not None:
            pairs += [(lo, lo2), (hi, hi2)]
        limits = max([limits] + [abs(x - y) for x, y in pairs])
    worst = {
        "urdf rnea": worst_relative(tau_u),
        "urdf crba": worst_relative(m_u),
        "rtb rne": worst_relative(tau_r),
        "rtb inertia": worst_relative(m_r),
    }
    ok = bool(max(fk) <= TOL and limits <= TOL and max(worst.values()) <= TOL)
    detail = ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
    note = f" ({ignored} ranges lower = upper taken as none, warned)" if ignored else ""
    return ok, f"{len(names)} joints, {chain_mass:.3f} kg: fk {fk[0]:.1e} m/m {fk[1]:.1e} rad, limits {limits:.1e}{note}, {detail}"


def main():
    dhx = sys.argv[1] if len(sys.argv) > 1 else "target/release/dhx"
    root = robots_dir()
    passed = failed = skipped = 0
    for rel, base, tip in CHAINS:
        path = REPO / rel[5:] if rel.startswith("repo:") else root / rel
        for convention in ("standard", "modified"):
            label = f"{rel} [{tip or 'default tip'}, {convention}]"
            try:
                ok, what = check(dhx, path, base, tip, convention)
            except Exception as e:  # one robot's failure never stops the rest
                ok, what = False, f"{type(e).__name__}: {e}"
            tag = "skip" if ok is None else ("ok  " if ok else "FAIL")
            print(f"{tag} {label}: {what}")
            skipped += ok is None
            passed += ok is True
            failed += ok is False
    print(f"dynamics: {passed} passed, {failed} failed, {skipped} without masses")
    sys.exit(0 if failed == 0 and passed > 0 else 1)


if __name__ == "__main__":
    main()

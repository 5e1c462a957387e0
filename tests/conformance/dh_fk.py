"""The forward kinematics of a dhx DH document, exactly as docs/formats.md defines it, and
the distance between two poses: shared by the conformance scripts."""

import math

import numpy as np


def rot(axis, t):
    c, s = math.cos(t), math.sin(t)
    if axis == "x":
        return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])
    if axis == "y":
        return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x, y, z):
    t = np.eye(4)
    t[:3, 3] = [x, y, z]
    return t


def dh_fk(doc, q):
    """FK(q) = base * A_1(q_1) ... A_n(q_n) * tool, exactly as docs/formats.md defines it."""
    t = np.array(doc["base"], dtype=float)
    for j, qi in zip(doc["joints"], q):
        theta, d = j["theta"], j["d"]
        if j["type"] == "revolute":
            theta += j["sign"] * qi
        else:
            d += j["sign"] * qi
        twist = rot("x", j["alpha"])
        if "beta" in j:
            twist = twist @ rot("y", j["beta"])
        if doc["convention"] == "standard":
            a = rot("z", theta) @ trans(0, 0, d) @ trans(j["a"], 0, 0) @ twist
        else:
            a = twist @ trans(j["a"], 0, 0) @ rot("z", theta) @ trans(0, 0, d)
        t = t @ a
    return t @ np.array(doc["tool"], dtype=float)


def errors(a, b):
    dp = np.linalg.norm(a[:3, 3] - b[:3, 3])
    r = a[:3, :3].T @ b[:3, :3]
    # atan2 of the rotation's axis vector and trace: exact near 0, where acos loses 1e-8
    v = np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
    dr = math.atan2(np.linalg.norm(v), np.trace(r) - 1.0)
    return dp, dr

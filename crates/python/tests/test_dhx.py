"""The Python package against independent implementations: Pinocchio's forward kinematics
of every conformance URDF (tests/conformance/pinocchio_fk.py's chains), through the result's
own FK and through the Robotics Toolbox model ``to_rtb()`` builds; the command's JSON; and
the error cases.

    pip install dist/dhx-*.whl pytest -r tests/conformance/requirements.txt
    DHX_BIN=target/release/dhx pytest crates/python/tests
"""

import json
import math
import os
import pathlib
import subprocess
import sys
import threading

import numpy as np
import pytest

import dhx

REPO = pathlib.Path(__file__).resolve().parents[3]
sys.path.insert(0, str(REPO / "tests" / "conformance"))

TOL = 1e-9


def conformance():
    """pinocchio_fk.py's chains and helpers, or a skip where Pinocchio is missing."""
    pytest.importorskip("pinocchio")
    import pinocchio_fk

    return pinocchio_fk


def chain_cases():
    try:
        import pinocchio_fk
    except ImportError:
        return []
    return [
        (rel, base, tip, convention)
        for rel, base, tip in pinocchio_fk.CHAINS
        for convention in ("standard", "modified")
    ]


@pytest.mark.parametrize("rel,base,tip,convention", chain_cases())
def test_fk_and_toolbox_model_equal_pinocchio(rel, base, tip, convention):
    pf = conformance()
    pin = pf.pin
    pytest.importorskip("roboticstoolbox")
    path = REPO / rel[5:] if rel.startswith("repo:") else pf.robots_dir() / rel
    # rounded.urdf as written, as the conformance script takes it
    exact = {"angular_tol": 1e-9} if rel.endswith("rounded.urdf") else {}
    r = dhx.extract(path, base=base, tip=tip, convention=convention, **exact)
    assert r.passed
    doc = r.to_dict()
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    base_link = base if base is not None else model.frames[1].name
    tip_link = doc["chain"]["tip"]
    names = [j.name for j in r.joints]
    robot = r.to_rtb()
    rng = np.random.default_rng(20121)
    for q in pf.samples(doc, rng):
        truth = pf.pin_fk(model, data, names, base_link, tip_link, q)
        for what, pose in (("fk", r.fk(q)), ("to_rtb", robot.fkine(q).A)):
            dp, dr = pf.errors(pose, truth)
            assert max(dp, dr) <= TOL, f"{what} at q={q}: {dp:.1e} m, {dr:.1e} rad"


@pytest.mark.parametrize("rel,base,tip,convention", chain_cases())
def test_toolbox_dynamics_equal_pinocchio(rel, base, tip, convention):
    """``to_rtb()``'s ``rne`` and ``inertia`` against Pinocchio's RNEA and CRBA on the
    source, every joint outside the chain held at zero (tests/conformance/dynamics_rt.py)."""
    pf = conformance()
    pytest.importorskip("roboticstoolbox")
    import dynamics_rt

    path = REPO / rel[5:] if rel.startswith("repo:") else pf.robots_dir() / rel
    r = dhx.extract(path, base=base, tip=tip, convention=convention)
    doc = r.to_dict()
    names = [j.name for j in r.joints]
    ref, gravity = dynamics_rt.reference(path, names, doc["chain"]["base"], doc["chain"]["tip"])
    if not any("inertial" in j for j in doc["joints"]):
        first = ref.model.getJointId(names[0])
        moved = [i for i in range(1, ref.model.njoints) if first in ref.model.supports[i]]
        assert sum(ref.model.inertias[i].mass for i in moved) == 0.0, "masses not carried"
        pytest.skip("no masses in the chain")
    robot = r.to_rtb()
    assert np.abs(np.asarray(robot.gravity) - gravity).max() <= 1e-12
    taus, masses = [], []
    for q, v, a in dynamics_rt.states(doc, np.random.default_rng(7)):
        taus.append((ref.rnea(q, v, a) + ref.resistance(v), np.asarray(robot.rne(q, v, a), dtype=float)))
        masses.append((ref.crba(q), np.asarray(robot.inertia(q), dtype=float)))
    assert dynamics_rt.worst_relative(taus) <= TOL
    assert dynamics_rt.worst_relative(masses) <= TOL


@pytest.mark.parametrize("name", sorted(p.name for p in (REPO / "assets/robots").glob("*.urdf")))
def test_the_document_is_the_commands(name):
    binary = os.environ.get("DHX_BIN")
    if not binary:
        pytest.skip("DHX_BIN names no dhx binary")
    path = REPO / "assets/robots" / name
    cli = subprocess.run(
        [binary, "extract", str(path), "-f", "json"], capture_output=True, text=True, check=True
    ).stdout
    r = dhx.extract(str(path))
    assert r.to_json() == cli
    assert r.to_dict() == json.loads(cli)
    # typed views agree with the document
    doc = json.loads(cli)
    assert r.table.shape == (len(doc["joints"]), 4)
    assert np.array_equal(r.base, np.array(doc["base"]))
    assert [j.name for j in r.joints] == [j["name"] for j in doc["joints"]]


def test_inputs_as_paths_text_and_bytes_give_one_table():
    path = REPO / "assets/robots/puma560.urdf"
    text = path.read_text()
    by_path = dhx.extract(path)
    by_text = dhx.extract(text)
    by_bytes = dhx.extract(text.encode())
    assert np.array_equal(by_path.table, by_text.table)
    assert np.array_equal(by_path.table, by_bytes.table)
    assert by_text.source.startswith("<memory>/")
    axes = dhx.extract((REPO / "assets/axes/puma560.axes.json").read_text())
    assert len(axes.joints) == 6
    traces = dhx.extract((REPO / "assets/traces/puma560_tracker.csv").read_text())
    assert len(traces.joints) == 6 and traces.to_dict()["measurement"]


def test_bad_input_raises_input_error_naming_file_and_element():
    with pytest.raises(dhx.InputError) as e:
        dhx.extract(REPO / "assets/robots/no_such_robot.urdf")
    assert "no_such_robot.urdf" in str(e.value)
    broken = (
        '<robot name="x"><link name="a"/>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>'
    )
    with pytest.raises(dhx.InputError) as e:
        dhx.extract(broken)
    assert 'joint "j"' in str(e.value) and '"b"' in str(e.value) and "line 1" in str(e.value)
    assert "<memory>/robot.urdf" in str(e.value)
    with pytest.raises(dhx.InputError) as e:
        dhx.extract(REPO / "assets/robots/ur5.urdf", tip="no_such_link")
    assert "no_such_link" in str(e.value)
    assert issubclass(dhx.InputError, dhx.DhxError)
    assert issubclass(dhx.VerificationError, dhx.DhxError)


@pytest.mark.parametrize(
    "option",
    [
        {"rel_tol": float("nan")},
        {"rel_tol": -1.0},
        {"angular_tol": float("inf")},
        {"samples": 0},
        {"samples": 10**7},
        {"convention": "craig"},
        {"x_rule": "nope"},
        {"units": 0.0},
        {"near_parallel_deg": 90.0},
    ],
)
def test_bad_options_are_value_errors(option):
    with pytest.raises(ValueError):
        dhx.extract(REPO / "assets/robots/ur5.urdf", **option)


def test_extraction_releases_the_interpreter():
    """Two threads extracting at once both finish, and give the same table."""
    path = str(REPO / "assets/robots/iiwa14.urdf")
    out = []

    def work():
        for _ in range(20):
            out.append(dhx.extract(path).table)

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(out) == 40 and all(np.array_equal(out[0], t) for t in out)


def test_str_shows_no_negative_zeros():
    text = str(dhx.extract(REPO / "assets/robots/ur5.urdf"))
    assert "-0.000000" not in text and "0.425000" in text


def test_repr_and_str_say_what_it_is():
    r = dhx.extract(REPO / "assets/robots/ur5.urdf")
    assert "6 joints" in repr(r) and "passed" in repr(r)
    assert "shoulder_pan_joint" in str(r)
    assert math.isclose(r.joints[0].d, 0.089159, abs_tol=1e-12)


def test_hayati_and_modified_rows_move_as_the_standard_table_does():
    """One robot, three parametrizations (standard, modified, Hayati's beta for the nearly
    parallel pair of the measured PUMA): the same tool poses."""
    traces = REPO / "assets/traces/puma560_tracker.csv"
    standard = dhx.extract(traces)
    modified = dhx.extract(traces, convention="modified")
    hayati = dhx.extract(traces, hayati=True)
    assert any(j.beta is not None for j in hayati.joints)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, 6)
        s = standard.fk(q)
        for other in (modified.fk(q), hayati.fk(q)):
            assert np.abs(s[:3, :3] - other[:3, :3]).max() < 1e-9
            assert np.abs(s[:3, 3] - other[:3, 3]).max() < 1e-9
    with pytest.raises(dhx.DhxError, match="Hayati"):
        pytest.importorskip("roboticstoolbox")
        hayati.to_rtb()


def cli(*args):
    binary = os.environ.get("DHX_BIN")
    if not binary:
        pytest.skip("DHX_BIN names no dhx binary")
    r = subprocess.run([binary, *args], capture_output=True, text=True)
    return r.returncode, r.stdout


@pytest.mark.parametrize(
    "rel", ["assets/robots/iiwa14.urdf", "assets/traces/puma560_tracker.csv", "assets/assemblies/puma560.glb"]
)
def test_axes_are_the_commands(rel):
    code, out = cli("axes", str(REPO / rel))
    assert code == 0
    a = dhx.axes(REPO / rel)
    assert a.to_json() == out
    assert len(a.axes) == len(json.loads(out)["axes"])


def test_chains_list_every_tip_with_its_joints():
    path = REPO / "assets/robots/ur5_gripper.urdf"
    code, out = cli("chains", str(path))
    c = dhx.chains(path)
    assert code == 0 and c.tree == out
    tips = {t.tip: t for t in c.tips}
    # every tip candidate the tree marks, with as many movable joints as it says
    for line in out.splitlines():
        if "tip candidate" in line:
            link = line.split("--> ")[-1].split()[0] if "-->" in line else line.split()[0]
            n = int(line.split("tip candidate: ")[1].split()[0])
            assert len(tips[link].joints) == n, line
    # and the default extraction's joints are one of them
    r = dhx.extract(path, tip="finger_left")
    assert [j.name for j in r.joints] == tips["finger_left"].joints
    with pytest.raises(dhx.InputError):
        dhx.chains("<robot name='x'><link name='a'/><link name='a'/></robot>")


def test_check_is_the_commands_and_flags_a_moved_joint():
    arm = REPO / "assets/check/mated_arm/mated_arm.urdf"
    moved = REPO / "assets/check/mated_arm/mated_arm_j2_moved_2mm.urdf"
    for path, disagrees in ((arm, False), (moved, True)):
        code, out = cli("check", str(path), "-f", "json")
        r = dhx.check(path)
        assert r.to_json() == out and code == (4 if disagrees else 0)
        assert r.disagrees == disagrees
    bad = [j["name"] for j in dhx.check(moved).joints if j["verdict"] == "disagrees"]
    assert bad == ["j2"]
    with pytest.raises(ValueError):
        dhx.check(arm, tol_angle=-1.0)


UR5_XACRO = REPO / "assets/robots/ur5_description/urdf/ur5.urdf.xacro"


def test_xacro_is_expanded_with_its_arguments():
    """The xacro UR5 is the URDF UR5 (the same FK at random joint positions); its prefix
    argument reaches every name; chains and axes read it too; a bad one names its line."""
    plain = dhx.extract(REPO / "assets/robots/ur5.urdf")
    xacro = dhx.extract(UR5_XACRO)
    left = dhx.extract(UR5_XACRO, xacro_args={"prefix": "left_"})
    assert [j.name for j in left.joints] == ["left_" + j.name for j in plain.joints]
    rng = np.random.default_rng(3)
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, 6)
        assert np.allclose(xacro.fk(q), plain.fk(q), atol=1e-12, rtol=0)
        assert np.allclose(left.fk(q), plain.fk(q), atol=1e-12, rtol=0)
    assert "left_wrist_3_link" in dhx.chains(UR5_XACRO, xacro_args={"prefix": "left_"}).tree
    assert len(dhx.axes(UR5_XACRO).to_dict()["axes"]) == 6
    bad = '<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n<link name="${nope}"/>\n</robot>\n'
    with pytest.raises(dhx.InputError) as e:
        dhx.extract(bad)
    assert ":2:" in str(e.value) and "name 'nope' is not defined" in str(e.value)
    with pytest.raises(dhx.InputError) as e:
        dhx.extract(UR5_XACRO, package_path=["/nonexistent"], xacro_args={"kinematics": "/etc/hostname"})
    assert "outside the model's folder" in str(e.value)

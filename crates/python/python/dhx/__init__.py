"""Exact Denavit-Hartenberg parameters of serial manipulators, in process.

The same pipeline as the ``dhx`` command (one engine, in Rust): read a robot description
(URDF, MJCF), an axes JSON file or a measured traces CSV, find the joint axes, compute the
DH table by line geometry, and verify it against its source.

>>> import dhx
>>> r = dhx.extract("assets/robots/ur5.urdf")          # doctest: +SKIP
>>> r.table                                           # doctest: +SKIP
array([[ 0.   ,  0.089,  0.   , -1.571], ...])          # theta, d, a, alpha per joint
>>> robot = r.to_rtb()                                # a roboticstoolbox DHRobot  # doctest: +SKIP

Errors are exceptions with the command's messages, which name the file and the element:
:class:`InputError` for bad input, :class:`VerificationError` (carrying the result) for a
table that does not reproduce its source.
"""

from __future__ import annotations

import contextlib
import copy
import json
import math
import os
import tempfile
from typing import (
    Any,
    Callable,
    Dict,
    Iterator,
    List,
    Mapping,
    NamedTuple,
    Optional,
    Sequence,
    Tuple,
    Union,
)

from . import _dhx

__version__: str = _dhx.__version__

DhxError = _dhx.DhxError
InputError = _dhx.InputError


class VerificationError(_dhx.VerificationError):
    """The table does not reproduce its source; :attr:`result` holds it (marked failed)."""

    def __init__(self, message: str, result: "Extraction") -> None:
        super().__init__(message)
        self.result = result


class Joint(NamedTuple):
    """One row of the table: metres and radians, as docs/formats.md defines them."""

    name: str
    type: str
    theta: float
    d: float
    a: float
    alpha: float
    sign: int
    relation: str
    beta: Optional[float] = None
    limits: Optional[Tuple[float, float]] = None


def _array(rows: Any) -> Any:
    import numpy as np

    return np.array(rows, dtype=float)


class Extraction:
    """A verified DH table and what was found on the way: the JSON document of
    ``dhx extract -f json`` (:meth:`to_dict`), with typed views of it.

    The rows, base, tool and warnings come from the extension directly; the whole document
    is parsed from its JSON only when asked for (:meth:`to_dict`, :attr:`choices`,
    :attr:`verification`, :attr:`source`), so a result costs no parse it does not need."""

    def __init__(self, parts: Tuple[Any, ...], text: str, passed: bool) -> None:
        rows, base, tool, robot, convention, warnings = parts
        self._raw_rows = rows
        self._joints: Optional[List[Joint]] = None
        self._base, self._tool = base, tool
        self._robot, self._convention, self._warnings = robot, convention, warnings
        self._text = text
        self._passed = passed
        self._parsed: Optional[Dict[str, Any]] = None

    @property
    def _rows(self) -> List[Joint]:
        if self._joints is None:
            self._joints = [
                Joint(n, k, th, d, a, al, sg, rel, beta, tuple(lim) if lim is not None else None)
                for (n, k, th, d, a, al, sg, rel, beta, lim) in self._raw_rows
            ]
        return self._joints

    @property
    def _doc(self) -> Dict[str, Any]:
        if self._parsed is None:
            self._parsed = json.loads(self._text)
        return self._parsed

    # -- the document -------------------------------------------------------------------
    def to_dict(self) -> Dict[str, Any]:
        """The JSON document, exactly as ``dhx extract -f json`` writes it (a copy)."""
        return copy.deepcopy(self._doc)

    def to_json(self) -> str:
        """The JSON document's text, byte for byte the command's."""
        return self._text

    @property
    def robot(self) -> str:
        return self._robot

    @property
    def source(self) -> str:
        return self._doc["source"]

    @property
    def convention(self) -> str:
        """``"standard"`` or ``"modified"``."""
        return self._convention

    @property
    def joints(self) -> List[Joint]:
        return list(self._rows)

    @property
    def table(self) -> Any:
        """The rows as a numpy array of shape (n, 4): theta, d, a, alpha (m, rad)."""
        return _array([[j.theta, j.d, j.a, j.alpha] for j in self._rows])

    @property
    def base(self) -> Any:
        """The base transform (4 x 4 numpy array): world to frame 0."""
        return _array(self._base)

    @property
    def tool(self) -> Any:
        """The tool transform (4 x 4 numpy array): last frame to the tool frame."""
        return _array(self._tool)

    @property
    def warnings(self) -> List[str]:
        return list(self._warnings)

    @property
    def choices(self) -> List[str]:
        """What the engine chose where geometry leaves a choice, joint by joint."""
        return list(self._doc.get("choices", []))

    @property
    def verification(self) -> Dict[str, Any]:
        return copy.deepcopy(self._doc.get("verification", {}))

    @property
    def passed(self) -> bool:
        """Whether the table reproduces its source within the verification's limits."""
        return self._passed

    # -- kinematics -----------------------------------------------------------------------
    def fk(self, q: Sequence[float]) -> Any:
        """The tool pose (4 x 4 numpy array) at joint positions ``q`` (the source's, rad or
        m): base, then each row's transform, then tool, as docs/formats.md defines them."""
        import numpy as np

        if len(q) != len(self._rows):
            raise ValueError(f"q has {len(q)} values, the robot {len(self._rows)} joints")
        t = np.array(self._base, dtype=float)
        modified = self._convention == "modified"
        for j, qi in zip(self._rows, q):
            theta, d = j.theta, j.d
            if j.type == "revolute":
                theta += j.sign * qi
            else:
                d += j.sign * qi
            t = t @ _link(theta, d, j.a, j.alpha, j.beta, modified)
        return t @ np.array(self._tool, dtype=float)

    def to_rtb(self) -> Any:
        """The table as a Robotics Toolbox for Python ``DHRobot`` (needs
        ``roboticstoolbox-python``): the same links as ``dhx extract --format python``,
        with the source's speed and torque limits and link masses where it has them, so
        ``rne`` and ``inertia`` work."""
        try:
            import numpy as np
            from roboticstoolbox import DHRobot, PrismaticDH, PrismaticMDH, RevoluteDH, RevoluteMDH
            from spatialmath import SE3
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError(
                "to_rtb needs the Robotics Toolbox for Python: pip install roboticstoolbox-python"
            ) from e
        modified = self._convention == "modified"
        links = []
        massive_prismatic = False
        for j, entry in zip(self._rows, self._doc["joints"]):
            if j.beta is not None:
                raise DhxError(
                    f"joint {j.name!r} is a Hayati row (beta): the toolbox's DH links cannot "
                    "express it; extract without hayati=True"
                )
            extra: Dict[str, Any] = {"name": j.name}
            if j.limits is not None:
                extra["qlim"] = list(j.limits)
            if j.sign < 0:
                extra["flip"] = True
            if "velocity" in entry:
                extra["qdlim"] = entry["velocity"]
            if "effort" in entry:
                extra["tlim"] = entry["effort"]
            inertial = entry.get("inertial")
            if inertial is not None:
                # the link's mass properties in its own frame; a URDF has no motor model
                extra.update(
                    m=inertial["mass"],
                    r=list(inertial["com"]),
                    I=np.array(inertial["inertia"], dtype=float),
                    Jm=entry.get("armature", 0.0),
                    G=1.0,
                    B=entry.get("damping", 0.0),
                    Tc=[entry.get("friction", 0.0), -entry.get("friction", 0.0)],
                )
                massive_prismatic |= j.type == "prismatic"
            if j.type == "prismatic":
                cls = PrismaticMDH if modified else PrismaticDH
                links.append(cls(theta=j.theta, a=j.a, alpha=j.alpha, offset=j.d, **extra))
            else:
                cls = RevoluteMDH if modified else RevoluteDH
                links.append(cls(d=j.d, a=j.a, alpha=j.alpha, offset=j.theta, **extra))
        robot = DHRobot(
            links,
            name=self._robot,
            base=SE3(np.array(self._base, dtype=float), check=False),
            tool=SE3(np.array(self._tool, dtype=float), check=False),
        )
        gravity = (self._doc.get("chain") or {}).get("gravity")
        if gravity is not None and any("inertial" in e for e in self._doc["joints"]):
            # the source root's -Z, in the base link's frame
            robot.gravity = np.array(gravity, dtype=float)
        if modified and massive_prismatic:
            # the toolbox's compiled rne is wrong for a modified-DH prismatic link with
            # mass (roboticstoolbox-python 1.5.0); its Python Newton-Euler is right
            robot.rne = robot.rne_python
        return robot

    def __repr__(self) -> str:
        state = "passed" if self.passed else "FAILED"
        return (
            f"<dhx.Extraction {self.robot!r}: {len(self._raw_rows)} joints, "
            f"{self.convention} DH, verification {state}>"
        )

    def __str__(self) -> str:
        lines = [f"{self.robot} ({self.convention} DH, m and rad, from {self.source})"]
        lines.append(f"{'joint':<24} {'type':<10} {'theta':>12} {'d':>12} {'a':>12} {'alpha':>12}")
        def shown(v: float) -> str:
            # six decimals, without the "-0.000000" of rounding noise
            text = f"{v:>12.6f}"
            return f"{0.0:>12.6f}" if text.strip() == "-0.000000" else text

        for j in self.joints:
            lines.append(
                f"{j.name:<24} {j.type:<10} {shown(j.theta)} {shown(j.d)} {shown(j.a)} {shown(j.alpha)}"
            )
        lines.append(f"verification: {'passed' if self.passed else 'FAILED'}")
        return "\n".join(lines)


def _link(theta: float, d: float, a: float, alpha: float, beta: Optional[float], modified: bool) -> Any:
    """One row's transform in closed form: standard Rz(theta) Tz(d) Tx(a) Rx(alpha) [Ry(beta)],
    modified Rx(alpha) Tx(a) Rz(theta) Tz(d)."""
    import numpy as np

    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    if modified:
        return np.array(
            [
                [ct, -st, 0.0, a],
                [st * ca, ct * ca, -sa, -d * sa],
                [st * sa, ct * sa, ca, d * ca],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    m = np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )
    if beta is not None:
        cb, sb = math.cos(beta), math.sin(beta)
        m = m @ np.array([[cb, 0.0, sb, 0.0], [0.0, 1.0, 0.0, 0.0], [-sb, 0.0, cb, 0.0], [0.0, 0.0, 0.0, 1.0]])
    return m


Source = Union[str, "os.PathLike[str]", bytes]


def _suffix(text: str) -> str:
    """The file ending the pipeline needs for in-memory text, from its content."""
    head = text.lstrip()[:4096]
    if head.startswith("<"):
        return ".xml" if "<mujoco" in head else ".urdf"
    if head.startswith("{"):
        return ".json"
    return ".csv"


def _is_text(source: str) -> bool:
    """A str is text (not a path) when it holds a line break or starts like a document."""
    s = source.lstrip()
    return "\n" in source or s.startswith("<") or s.startswith("{")


@contextlib.contextmanager
def _as_path(source: Source) -> Iterator[Tuple[str, Callable[..., Any]]]:
    """A path for ``source``: itself, or for in-memory text a file in a temporary folder
    (named after the kind its content shows). Yields the path and a caller that runs a
    function of it with that file's name shown as ``<memory>/NAME`` in what comes back and
    in errors."""
    if isinstance(source, bytes):
        text: Optional[str] = source.decode("utf-8", errors="strict")
    elif isinstance(source, str) and _is_text(source):
        text = source
    else:
        text = None
    if text is None:
        yield os.fspath(source), lambda f, p, **kw: f(p, **kw)
        return
    with tempfile.TemporaryDirectory(prefix="dhx-") as folder:
        name = "robot" + _suffix(text)
        path = os.path.join(folder, name)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        shown_name = f"<memory>/{name}"

        def show(value: Any) -> Any:
            if isinstance(value, str):
                return value.replace(json.dumps(path)[1:-1], shown_name).replace(path, shown_name)
            if isinstance(value, (list, tuple)):
                return type(value)(show(v) for v in value)
            return value

        def run(f: Callable[..., Any], p: str, **kw: Any) -> Any:
            try:
                return show(f(p, **kw))
            except InputError as e:
                raise InputError(show(str(e))) from None

        yield path, run


def _xacro_options(
    xacro_args: Optional[Mapping[str, str]],
    package_path: Optional[Sequence[Union[str, "os.PathLike[str]"]]],
) -> Dict[str, Any]:
    """The extension's form of the xacro options: argument pairs and path strings."""
    return dict(
        xacro_args=[(str(k), str(v)) for k, v in xacro_args.items()] if xacro_args else None,
        package_path=[os.fspath(p) for p in package_path] if package_path else None,
    )


def extract(
    source: Source,
    *,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    convention: str = "standard",
    x_rule: str = "home-zero",
    hayati: bool = False,
    snap: Optional[Tuple[float, float]] = None,
    units: Optional[float] = None,
    prismatic: Optional[Sequence[str]] = None,
    samples: int = 8,
    angular_tol: Optional[float] = None,
    rel_tol: float = 1e-9,
    linear_tol: Optional[float] = None,
    near_parallel_deg: float = 1.0,
    xacro_args: Optional[Mapping[str, str]] = None,
    package_path: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
) -> Extraction:
    """The verified DH table of a robot: ``dhx extract`` in process.

    ``source`` is a path (``str`` or ``os.PathLike``) to a URDF, MJCF (``.xml``), axes JSON
    or traces CSV file, or the file's text itself (``bytes``, or a ``str`` holding a line
    break); in-memory text has no folder, so a URDF's relative mesh paths are not read.
    The options are the command's (``dhx extract --help``): ``base``/``tip`` links of the
    chain, ``convention`` ``"standard"`` or ``"modified"``, ``x_rule`` ``"home-zero"`` or
    ``"a-positive"``, ``hayati`` rows for nearly parallel pairs, ``snap=(angle rad,
    length m)`` to round a URDF, ``units`` (metres per file unit of axes and traces),
    ``prismatic`` joint names of traces, ``samples`` of the verification, and the
    tolerances. A xacro file is expanded by dhx itself: ``xacro_args`` are its arguments
    (``{"prefix": "left_"}``, as ``--xacro-arg prefix:=left_``), ``package_path`` the folders
    ``$(find pkg)`` searches (``"NAME=DIR"`` names a package's folder).

    Raises :class:`InputError` for bad input (the message names the file and the element),
    :class:`VerificationError` for a table that fails its verification (``.result`` holds
    it), ``ValueError`` for a bad option.
    """
    options = dict(
        base=base,
        tip=tip,
        convention=convention,
        x_rule=x_rule,
        hayati=hayati,
        snap=tuple(snap) if snap is not None else None,
        units=units,
        prismatic=list(prismatic) if prismatic is not None else None,
        samples=samples,
        angular_tol=angular_tol,
        rel_tol=rel_tol,
        linear_tol=linear_tol,
        near_parallel_deg=near_parallel_deg,
        **_xacro_options(xacro_args, package_path),
    )
    with _as_path(source) as (path, shown):
        passed, doc_text, message, *parts = shown(_dhx.extract_json, path, **options)
    result = Extraction(tuple(parts), doc_text, passed)
    if not passed:
        raise VerificationError(message, result)
    return result


class Document:
    """A machine document of dhx (an axes file, a check report) and the warnings that came
    with it."""

    def __init__(self, text: str, warnings: List[str]) -> None:
        self._text = text
        self._warnings = warnings
        self._parsed: Optional[Dict[str, Any]] = None

    def to_dict(self) -> Dict[str, Any]:
        """The document as the command writes it (a copy)."""
        if self._parsed is None:
            self._parsed = json.loads(self._text)
        return copy.deepcopy(self._parsed)

    def to_json(self) -> str:
        """The document's text, byte for byte the command's."""
        return self._text

    @property
    def warnings(self) -> List[str]:
        return list(self._warnings)

    def __repr__(self) -> str:
        return f"<dhx.{type(self).__name__}: {len(self._text)} bytes, {len(self._warnings)} warning(s)>"


class Axes(Document):
    """Joint axes as ``dhx axes`` writes them (docs/formats.md: the axes file); a joint of a
    CAD assembly without evidence is ``None`` in :attr:`axes`, and named in the warnings."""

    @property
    def axes(self) -> List[Optional[Dict[str, Any]]]:
        return self.to_dict()["axes"]


class CheckReport(Document):
    """A URDF's joints against its own meshes, as ``dhx check -f json`` writes it
    (docs/check.md)."""

    def __init__(self, text: str, disagrees: bool, warnings: List[str]) -> None:
        super().__init__(text, warnings)
        self._disagrees = disagrees

    @property
    def disagrees(self) -> bool:
        """Whether some joint with evidence disagrees with its meshes (``dhx check`` exits 4)."""
        return self._disagrees

    @property
    def joints(self) -> List[Dict[str, Any]]:
        return self.to_dict()["joints"]


class Tip(NamedTuple):
    """A chain a robot description offers: from a root link to a leaf, through these
    movable joints."""

    root: str
    tip: str
    joints: List[str]


class Chains(NamedTuple):
    """A robot description's tree (the text ``dhx chains`` prints) and its tip candidates."""

    tree: str
    tips: List[Tip]


def axes(
    source: Source,
    *,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    units: Optional[float] = None,
    prismatic: Optional[Sequence[str]] = None,
    xacro_args: Optional[Mapping[str, str]] = None,
    package_path: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
) -> Axes:
    """The joint axes a file shows, as ``dhx axes`` writes them: from a URDF or MJCF chain,
    an axes file, traces, or a CAD assembly (part folder, glTF, STL/OBJ parts). Raises
    :class:`InputError` for bad input."""
    with _as_path(source) as (path, shown):
        text, warnings = shown(
            _dhx.axes_json,
            path,
            base=base,
            tip=tip,
            units=units,
            prismatic=list(prismatic) if prismatic is not None else None,
            **_xacro_options(xacro_args, package_path),
        )
    return Axes(text, list(warnings))


def chains(
    source: Source,
    *,
    xacro_args: Optional[Mapping[str, str]] = None,
    package_path: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
) -> Chains:
    """A URDF's, xacro file's or MJCF's tree and the chains it offers (choose
    ``base``/``tip`` from them), as ``dhx chains`` shows it. Raises :class:`InputError` for
    bad input."""
    with _as_path(source) as (path, shown):
        tree, tips = shown(_dhx.chains, path, **_xacro_options(xacro_args, package_path))
    return Chains(tree, [Tip(r, t, list(j)) for r, t, j in tips])


def check(
    source: Union[str, "os.PathLike[str]"],
    *,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    package_path: Optional[Sequence[Union[str, "os.PathLike[str]"]]] = None,
    tol_angle: float = 2e-3,
    tol_offset: float = 5e-4,
) -> CheckReport:
    """A URDF's joint axes against the coaxial features of its own visual meshes, as
    ``dhx check`` does: ``package_path`` folders resolve ``package://`` (then
    ``ROS_PACKAGE_PATH``). A path only: the meshes are found from the file's folder.
    Raises :class:`InputError` for bad input; a disagreement is
    :attr:`CheckReport.disagrees`, not an exception."""
    text, disagrees, warnings = _dhx.check_json(
        os.fspath(source),
        base=base,
        tip=tip,
        package_path=[os.fspath(p) for p in package_path] if package_path is not None else None,
        tol_angle=tol_angle,
        tol_offset=tol_offset,
    )
    return CheckReport(text, disagrees, list(warnings))


__all__ = [
    "Axes",
    "CheckReport",
    "Chains",
    "Document",
    "Tip",
    "axes",
    "chains",
    "check",
    "DhxError",
    "Extraction",
    "InputError",
    "Joint",
    "VerificationError",
    "extract",
    "__version__",
]

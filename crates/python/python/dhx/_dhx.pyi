"""The extension module (Rust, PyO3) behind ``dhx``: use ``dhx.extract`` rather than this."""

from typing import List, Optional, Sequence, Tuple

__version__: str

class DhxError(Exception): ...
class InputError(DhxError): ...
class VerificationError(DhxError): ...

Row = Tuple[str, str, float, float, float, float, int, str, Optional[float], Optional[Tuple[float, float]]]
Matrix = List[List[float]]

def extract_json(
    path: str,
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
    xacro_args: Optional[Sequence[Tuple[str, str]]] = None,
    package_path: Optional[Sequence[str]] = None,
) -> Tuple[bool, str, str, List[Row], Matrix, Matrix, str, str, List[str]]:
    """(passed, JSON document, why verification failed, rows, base, tool, robot,
    convention, warnings)."""

def axes_json(
    path: str,
    *,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    units: Optional[float] = None,
    prismatic: Optional[Sequence[str]] = None,
    xacro_args: Optional[Sequence[Tuple[str, str]]] = None,
    package_path: Optional[Sequence[str]] = None,
) -> Tuple[str, List[str]]:
    """(the axes file's JSON, warnings)."""

def chains(
    path: str,
    *,
    xacro_args: Optional[Sequence[Tuple[str, str]]] = None,
    package_path: Optional[Sequence[str]] = None,
) -> Tuple[str, List[Tuple[str, str, List[str]]]]:
    """(the tree's text, each tip candidate as (root, tip, movable joints))."""

def check_json(
    path: str,
    *,
    base: Optional[str] = None,
    tip: Optional[str] = None,
    package_path: Optional[Sequence[str]] = None,
    tol_angle: float = 2e-3,
    tol_offset: float = 5e-4,
) -> Tuple[str, bool, List[str]]:
    """(the check document's JSON, whether a joint disagrees, warnings)."""

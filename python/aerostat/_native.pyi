"""Type stubs of aerostat._native, the compiled part of the package (PyO3). Use the functions of
:mod:`aerostat`: they take keywords with units and return :class:`aerostat.Result` objects."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

# (name, kind, data, valid): kind "f8" / "i8" / "b1" with little-endian bytes, "str" / "obj"
# with a list, "null" with the row count; valid is a bytearray of 0/1 per row, or None.
_Column = Tuple[str, str, Any, Optional[bytearray]]
_Table = Tuple[int, List[_Column]]
_Document = Tuple[Dict[str, Any], Dict[str, _Table]]

VERSION: str

class AerostatError(Exception): ...
class SolverError(AerostatError): ...
class DatabaseError(AerostatError): ...
class InfeasibleError(AerostatError): ...

def ascent_doc(design: Dict[str, Any], method_name: str) -> _Document: ...
def profile_doc(
    design: Dict[str, Any], length_m: float, method_name: str, nearest_step: bool, node_spacing_m: float
) -> _Document: ...
def verify_doc(design: Dict[str, Any], length_m: float, elements: int, vertical_start: bool) -> _Document: ...
def envelope_doc(design: Dict[str, Any], tether_length_m: float, winds: str, samples: int) -> _Document: ...
def climate_doc(
    design: Dict[str, Any],
    diameter_m: float,
    tether_length_m: float,
    profiles: str,
    filters: List[Optional[str]],
    limits: List[Optional[float]],
    allow_grounded: bool,
) -> _Document: ...
def availability_doc(
    design: Dict[str, Any],
    profiles: str,
    filters: List[Optional[str]],
    availability: float,
    limits: List[Optional[float]],
    allow_grounded: bool,
    objective: str,
    d_step_m: float,
) -> _Document: ...
def build(
    path: str,
    design: Dict[str, Any],
    d_min_m: Optional[float],
    d_max_m: float,
    d_step_m: float,
    length_samples: int,
    winds: Optional[str],
    wind_samples: int,
    threads: Optional[int],
    progress: Optional[Callable[[int, int], Any]],
) -> Dict[str, Any]: ...
def batch_columns() -> List[str]: ...
def design_keywords() -> List[str]: ...
def parameters(design: Dict[str, Any]) -> Dict[str, Any]: ...
def read_csv_cells(path: str) -> Tuple[List[str], List[List[str]]]: ...

class Database:
    def __init__(self, path: str) -> None: ...
    def metadata(self) -> Dict[str, Any]: ...
    def query_doc(
        self,
        target: Sequence[Optional[float]],
        limits: Sequence[Optional[float]],
        metric_name: str,
        wind_speed_m_per_s: Optional[float],
    ) -> _Document: ...
    def batch_doc(
        self,
        header: List[str],
        rows: List[List[str]],
        limits: Sequence[Optional[float]],
        metric_name: str,
        wind_speed_m_per_s: Optional[float],
        progress: Optional[Callable[[int, int], Any]],
    ) -> _Document: ...
    def design_doc(
        self,
        wind_min_m_per_s: float,
        wind_max_m_per_s: float,
        limits: Sequence[Optional[float]],
        allow_grounded: bool,
        objective: str,
    ) -> _Document: ...

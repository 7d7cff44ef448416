"""aerostat: design tethered spherical helium balloons, from Python.

The same model as the ``aerostat`` command line (Ni et al. 2025, "Predicting the ascent of
high-altitude tethered spherical balloons"; equation numbers are the paper's), compiled from the
same Rust library: every function here resolves the design as the CLI does, runs the same code
and returns the numbers its ``--json`` prints, to the last digit.

Units are SI and every name carries its unit (``diameter_m``, ``tension_top_n``,
``stress_max_pa``). The defaults are the paper's Table 1 balloon, the ``hatasim`` model profile
and the continuous tether method, as on the command line.

>>> import aerostat
>>> r = aerostat.ascent(diameter_m=5, wind_speed_m_per_s=3)
>>> round(r.summary["max_altitude_m"], 3)
1052.148
>>> df = r.to_pandas()          # the ascent path, one row per equilibrium

Functions: :func:`ascent`, :func:`profile`, :func:`verify`, :func:`envelope` (one design),
:func:`build` (a design database) and :func:`open` (a database: ``.query``, ``.batch``,
``.design``). Each returns a :class:`Result` (or, for ``build``, a summary dict).

Errors: bad input raises ``ValueError`` (or ``TypeError`` for a wrong type or an unknown
keyword) with the CLI's message; a failure that is not bad input raises :class:`AerostatError`
or one of its subclasses :class:`SolverError`, :class:`DatabaseError`, :class:`InfeasibleError`.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import AerostatError, DatabaseError, InfeasibleError, SolverError
from ._result import Result, _result
from ._targets import _target_cells

if TYPE_CHECKING:  # pragma: no cover
    from typing_extensions import TypedDict, Unpack

    class Design(TypedDict, total=False):
        """The design keywords (each a CLI design flag without its dashes)."""

        config: Union[str, "os.PathLike[str]"]
        model: str
        wind_profile: Union[str, "os.PathLike[str]", Any]
        wind_format: str
        body: Union[str, "os.PathLike[str]"]
        # <generated: design parameters types (tests/parameters.rs; make docs)>
        diameter_m: float
        envelope_mass_kg: float
        payload_mass_kg: float
        tether_diameter_m: float
        tether_density_kg_per_m3: float
        elastic_modulus_pa: float
        failure_strength_pa: float
        wind_speed_m_per_s: float
        reference_height_m: float
        shear_exponent: float
        wind_direction_deg: float
        veer_deg_per_km: float
        ground_altitude_m: float
        segment_length_m: float
        initial_step_m: float
        step_factor: float
        min_step_m: float
        ground_tolerance_m: float
        ode_relative_tolerance: float
        path_tolerance_m: float
        # </generated>


__version__: str = _native.VERSION

__all__ = [
    "AerostatError",
    "Database",
    "DatabaseError",
    "InfeasibleError",
    "Result",
    "SolverError",
    "ascent",
    "availability_design",
    "build",
    "climate",
    "envelope",
    "open",
    "parameters",
    "profile",
    "verify",
]

_FILES_DOC = """
    Design keywords (any of them; the rest keep their Table 1 value, or the config file's):
        config: TOML file with any of [balloon], [tether], [wind], [site], [numerics], [model].
        model: model profile, "hatasim" (the paper's published numbers, default) or "paper"
            (the equations as printed).
        wind_profile: a measured wind profile, replacing the power law: a CSV with columns
            height_m,speed_m_per_s[,direction_deg] (heights above ground; linear between
            points), a University of Wyoming TEXT:LIST (knots or m/s) or TEXT:CSV answer, an
            SPC/SHARPpy %RAW% sounding or an IGRA 2 file of one sounding (heights above sea
            level, measured from ground_altitude_m when given, else from the sounding's surface,
            which becomes the ground altitude); or a pandas / polars DataFrame with the CSV's
            columns.
        wind_format: "csv", "wyoming", "wyoming-csv", "spc" or "igra" (default: detected from
            the file's content).
        body: a lifting body instead of the sphere: a CSV of its coefficients against the angle
            of attack, alpha_deg,lift_coefficient,moment_coefficient[,drag_coefficient]
            (forces on V^(2/3), moment on V about the centre of volume; no drag column: the
            sphere's drag law); diameter_m is then the equivalent-sphere diameter. Results gain
            trim_alpha_deg, lift_n (README "Beyond the sphere").
"""

# <generated: design parameters doc (tests/parameters.rs; make docs)>
_PARAMETERS_DOC = """
        diameter_m: Balloon diameter D [m] (Table 1: 5).
        envelope_mass_kg: Envelope mass [kg] (Table 1: 5).
        payload_mass_kg: Payload mass [kg] (Table 1: 5).
        tether_diameter_m: Tether diameter d [m] (Table 1: 0.006).
        tether_density_kg_per_m3: Tether density [kg/m³] (Table 1: 970).
        elastic_modulus_pa: Tether Young's modulus E [Pa] (Table 1: 9.5e10).
        failure_strength_pa: Tether failure strength for the safety factor [Pa] (1.06e9, UHMWPE).
        wind_speed_m_per_s: Reference wind speed v_ref [m/s] (Table 1: 3).
        reference_height_m: Reference height of the wind [m above ground] (Table 1: 10).
        shear_exponent: Wind shear exponent α [-] (Table 1: 0.2).
        wind_direction_deg: The direction the wind blows from at the ground [deg clockwise from
            north] (270, from the west, the drift pointing east); a profile whose levels give
            directions uses those.
        veer_deg_per_km: The turn of the wind's direction with height, clockwise (veering) positive
            [deg/km] (0); a wind that turns puts the tether in three dimensions; 0 with a profile
            that gives its own directions.
        ground_altitude_m: Ground altitude [m above sea level] (Table 1: 0).
        segment_length_m: Segment length K of the segment method [m] (Table 1: 0.1).
        initial_step_m: Initial altitude step of the stepped ascent [m] (Table 1: 1).
        step_factor: Step factor after an infeasible altitude [-] (Table 1: 0.01).
        min_step_m: Smallest altitude step of the stepped ascent [m] (0.01, hard-coded in HATASIM).
        ground_tolerance_m: Ground threshold ε of the segment stop rule [m] (Table 1: 0.001).
        ode_relative_tolerance: Relative tolerance of the ODE integrator [-] (1e-8).
        path_tolerance_m: Interpolation tolerance of the continuous ascent path [m] (0.05).
"""
# </generated>

DESIGN_DOC = _FILES_DOC + _PARAMETERS_DOC

# --- arguments -----------------------------------------------------------------------------


def _winds(spec: Any, what: str = "wind_m_per_s") -> str:
    """Wind speeds as the CLI writes them: a 2-tuple (a, b) is the range a:b, a list the speeds."""
    if isinstance(spec, str):
        return spec
    if isinstance(spec, tuple) and len(spec) == 2:
        return f"{_number(spec[0], what)}:{_number(spec[1], what)}"
    try:
        speeds = [_number(v, what) for v in spec]
    except TypeError:
        raise TypeError(
            f"{what} = {spec!r} is invalid: give a range (a, b), a list of speeds or the CLI's text"
        ) from None
    return ",".join(speeds)


def _number(v: Any, what: str) -> str:
    """A number as text that reads back exactly (8.0 as "8", as a user writes it on the CLI)."""
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise TypeError(f"{what}: {v!r} is not a number") from None
    return str(int(f)) if f.is_integer() and abs(f) < 1e15 else repr(f)


def _switch(v: Any, name: str) -> bool:
    """A switch: True or False only (a string such as "no" is not a switch)."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    raise ValueError(f"{name} = {v!r} is invalid: must be True or False")


def _whole(v: Any, name: str) -> int:
    """A count: an int only (40.7 is not truncated, True is not 1), not negative."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
        raise ValueError(f"{name} = {v!r} is invalid: must be a whole number (an int)")
    if v < 0:
        raise ValueError(f"{name} = {v} is invalid: must be a whole number ≥ 0")
    return int(v)


_FRAMES: Optional[str] = None  # a folder for wind profiles given as data frames


def _profile_file(frame: Any) -> str:
    """A pandas or polars data frame (columns height_m, speed_m_per_s[, direction_deg]) as a CSV
    file that the CLI's reader reads, named by a checksum of its content: the same reader and
    checks as a file (the record names the file and its checksum)."""
    global _FRAMES
    if hasattr(frame, "write_csv"):  # polars
        text = frame.write_csv()
    else:  # pandas
        text = frame.to_csv(index=False)
    if _FRAMES is None:
        import atexit
        import shutil
        import tempfile

        _FRAMES = tempfile.mkdtemp(prefix="aerostat-profiles-")
        atexit.register(shutil.rmtree, _FRAMES, True)
    import hashlib

    path = os.path.join(_FRAMES, "frame-" + hashlib.sha256(text.encode()).hexdigest()[:16] + ".csv")
    if not os.path.exists(path):
        from pathlib import Path  # (this module's `open` is the database's)

        Path(path + ".part").write_text(text, encoding="utf-8")
        os.replace(path + ".part", path)
    return path


def _design(design: Mapping[str, Any]) -> Dict[str, Any]:
    def value(k: str, v: Any) -> Any:
        if k == "wind_profile" and v is not None and (hasattr(v, "to_csv") or hasattr(v, "write_csv")):
            return _profile_file(v)
        return os.fspath(v) if k in ("config", "wind_profile") and v is not None else v

    return {k: value(k, v) for k, v in design.items()}


def _document(fn: Callable[..., Any], doc_extra: str = DESIGN_DOC) -> Callable[..., Any]:
    fn.__doc__ = (fn.__doc__ or "") + doc_extra
    return fn


# --- one design ----------------------------------------------------------------------------


@_document
def parameters(**design: Unpack[Design]) -> Dict[str, Any]:
    """The resolved parameters of a design (``aerostat config``): defaults (Table 1), then the
    config file, then the keywords, validated; a dict of [balloon], [tether], [wind], [site],
    [numerics] and [model], each value in the unit its name gives.
    """
    return _native.parameters(_design(design))


@_document
def ascent(*, method: str = "continuous", **design: Unpack[Design]) -> Result:
    """The ascent of one balloon as tether is paid out (``aerostat ascent --json``).

    Paper Algorithm 1: the equilibrium (Eqs 7-25) at each released length up to L_max, where the
    tether meets the ground tangentially; the maximum altitude H_max.

    Args:
        method: tether solver, "continuous" (the K -> 0 ODE, default) or "segments" (the
            paper's segment march with segment length K).

    Returns:
        ``summary``: max_altitude_m, max_length_m, drift_at_max_length_m, max_tension_n,
        max_stress_pa, min_safety_factor, limit, … ; table ``path`` (main): tether_length_m,
        altitude_m, drift_m, tension_top_n, tension_ground_n, stress_max_pa, deformed_length_m.
    """
    return _result(_native.ascent_doc(_design(design), method), "path")


@_document
def profile(
    length_m: float,
    *,
    method: str = "continuous",
    nearest_step: bool = False,
    node_spacing_m: float = 1.0,
    **design: Unpack[Design],
) -> Result:
    """The equilibrium at one released tether length (``aerostat profile --json``).

    Args:
        length_m: released (unstretched) tether length L [m], within [0, L_max].
        method: "continuous" (default) or "segments".
        nearest_step: HATASIM compatibility: the stepped ascent's step nearest to length_m
            instead of the exact length (segments only).
        node_spacing_m: spacing of the continuous method's node table [m] (segments: every
            segment).

    Returns:
        ``summary``: altitude_m, drift_m, tension_top_n, tension_ground_n, angle_top_rad,
        angle_ground_rad, stress_max_pa, safety_factor, deformed_length_m, net_lift_n,
        balloon_drag_n, … ; table ``nodes`` (main): arc_length_m, drift_m, altitude_m,
        tension_n, angle_rad, stress_pa, from the balloon down to the anchor.
    """
    return _result(
        _native.profile_doc(_design(design), float(length_m), method, _switch(nearest_step, "nearest_step"), float(node_spacing_m)),
        "nodes",
    )


@_document
def verify(length_m: float, *, elements: int = 40, vertical_start: bool = False, **design: Unpack[Design]) -> Result:
    """One released length with the segment, continuous and finite-element models (paper §4;
    ``aerostat verify --json``).

    Args:
        length_m: released tether length L [m], within (0, L_max].
        elements: finite elements of equal unstretched length, 1-2000 (Eqs 27-37).
        vertical_start: start the FE Newton iteration from the vertical hanging tether instead
            of the continuous solution (slower; the same equilibrium).

    Returns:
        ``summary``: tether_length_m, ``methods`` (segments, continuous, fem: altitude_m,
        drift_m, tension_top_n, tension_ground_n, …), ``gaps`` between each pair (shape_m,
        tension_percent), max_shape_gap_m, max_tension_gap_percent.
    """
    return _result(
        _native.verify_doc(_design(design), float(length_m), _whole(elements, "elements"), _switch(vertical_start, "vertical_start"))
    )


@_document
def envelope(
    diameter_m: Optional[float] = None,
    tether_length_m: Optional[float] = None,
    *,
    wind_m_per_s: Any = (1.0, 8.0),
    samples: int = 21,
    **design: Unpack[Design],
) -> Result:
    """One design (D, L) across a range of wind speeds (``aerostat envelope --json``): where it
    flies, how far it drifts, how hard it pulls; grounded (L > L_max) where the wind is too strong.

    Args:
        diameter_m: balloon diameter D [m] (default: the config's, Table 1: 5).
        tether_length_m: released tether length L [m] (required).
        wind_m_per_s: reference wind speeds [m/s] at reference_height_m: a range ``(a, b)`` of
            ``samples`` evenly spaced speeds, a list of speeds, or the CLI's text ("1:8", "1,2,5").
        samples: speeds of a range.

    Returns:
        ``summary``: ``design`` (diameter_m, tether_length_m, reference_height_m, model) and
        ``worst`` (each quantity's worst value and the speed where it occurs); table ``rows``
        (main): wind_speed_m_per_s, status (free/grounded), altitude_m, drift_m, tension_top_n,
        tension_ground_n, stress_max_pa, safety_factor, max_length_m, max_altitude_m.
    """
    if tether_length_m is None:
        raise TypeError("envelope() needs tether_length_m [m]")
    d = _design(design)
    if diameter_m is not None:
        d["diameter_m"] = diameter_m
    return _result(_native.envelope_doc(d, float(tether_length_m), _winds(wind_m_per_s), _whole(samples, "samples")), "rows")


# --- a site's climate ----------------------------------------------------------------------

_LIMIT_NAMES = ("min_altitude_m", "max_altitude_m", "min_drift_m", "max_drift_m", "max_stress_pa", "min_safety_factor", "max_diameter_m", "max_length_m", "min_east_m", "max_east_m", "min_north_m", "max_north_m")


def _profile_set(profiles: Any) -> str:
    """A set of profiles: a path (folder, IGRA 2 file, long table), or a pandas / polars data
    frame in the long table's columns (profile_id, height_m, speed_m_per_s[, direction_deg]
    [, weight][, time]), written to a CSV the CLI's reader reads."""
    if profiles is None:
        raise TypeError("profiles is required: a folder of soundings, an IGRA 2 file, a long table or a data frame")
    if hasattr(profiles, "to_csv") or hasattr(profiles, "write_csv"):
        return _profile_file(profiles)
    return os.fspath(profiles)


def _filters(from_date: Any, to_date: Any, hours: Any, months: Any, stations: Any = None) -> List[Optional[str]]:
    def text(v: Any) -> Optional[str]:
        if v is None:
            return None
        if isinstance(v, (list, tuple, range)):
            return ",".join(str(int(x)) for x in v)
        return str(v)

    return [text(from_date), text(to_date), text(hours), text(months), None if stations is None else os.fspath(stations)]


@_document
def climate(
    diameter_m: Optional[float] = None,
    tether_length_m: Optional[float] = None,
    *,
    profiles: Any = None,
    from_date: Any = None,
    to_date: Any = None,
    hours: Any = None,
    months: Any = None,
    stations: Any = None,
    allow_grounded: bool = False,
    **design_and_limits: Any,
) -> Result:
    """A design (D, L) in every measured profile of a site (``aerostat climate --json``): one
    row per profile and the availability — the weighted share of the usable profiles where
    every requirement is met.

    Args:
        diameter_m: balloon diameter D [m] (required).   tether_length_m: released length L [m].
        profiles: a folder of soundings, an IGRA 2 station file, a long table (CSV or Parquet:
            profile_id, height_m, speed_m_per_s[, direction_deg][, weight][, time]) or a data
            frame with the long table's columns.
        from_date, to_date: keep profiles from / up to these days ("YYYY-MM-DD", inclusive).
        hours: keep these hours (UTC), e.g. (0, 12) or "0,12".   months: e.g. "6-8" or (12, 1, 2).
        stations: NOAA's IGRA 2 station list (igra2-station-list.txt): each station's elevation
            is its soundings' ground (unless ground_altitude_m gives one).
        min_altitude_m … max_north_m: the requirements, as :meth:`Database.design` takes them.
        allow_grounded: count a grounded tether (L > L_max) as flying.

    Returns:
        ``summary``: ``design`` (diameter_m, tether_length_m, requirements, profiles …) and
        ``summary`` (availability, percentiles of altitude_m, drift_m, tension_top_n, worst,
        lost_to); table ``rows`` (main): profile_id, time, weight, status (free / grounded /
        skipped / error), reason, altitude_m, drift_m, east_m, north_m, tensions, stress,
        safety factor, L_max, H_max, meets, misses.
    """
    if diameter_m is None or tether_length_m is None:
        raise TypeError("climate() needs diameter_m and tether_length_m [m]")
    limits = [_limit(design_and_limits.pop(n, None), n) for n in _LIMIT_NAMES]
    return _result(
        _native.climate_doc(
            _design(design_and_limits),
            float(diameter_m),
            float(tether_length_m),
            _profile_set(profiles),
            _filters(from_date, to_date, hours, months, stations),
            limits,
            _switch(allow_grounded, "allow_grounded"),
        ),
        "rows",
    )


@_document
def availability_design(
    availability: float,
    *,
    profiles: Any = None,
    from_date: Any = None,
    to_date: Any = None,
    hours: Any = None,
    months: Any = None,
    stations: Any = None,
    allow_grounded: bool = False,
    objective: str = "diameter",
    d_step_m: float = 0.25,
    **design_and_limits: Any,
) -> Dict[str, Any]:
    """The smallest balloon (then the shortest tether) that meets every requirement in at least
    ``availability`` of a site's profiles (``aerostat design --profiles … --availability A
    --json``).

    Args:
        availability: the share of the profiles (by weight) to fly in, within (0, 1].
        profiles, from_date, to_date, hours, months, stations: the set, as :func:`climate` takes it.
        min_altitude_m … max_north_m, allow_grounded: the requirements.
        objective: "diameter" (smallest balloon, then shortest tether) or "length".
        d_step_m: the scan's step in diameter [m] before the bisection.

    Returns:
        A dict: status, design (diameter_m, tether_length_m), availability (counted on the
        answer's climate), availability_target, binding, requirements, lost_profiles,
        skipped_profiles, summary, scan.
    """
    limits = [_limit(design_and_limits.pop(n, None), n) for n in _LIMIT_NAMES]
    result = _result(
        _native.availability_doc(
            _design(design_and_limits),
            _profile_set(profiles),
            _filters(from_date, to_date, hours, months, stations),
            float(availability),
            limits,
            _switch(allow_grounded, "allow_grounded"),
            objective,
            float(d_step_m),
        )
    )
    return result.to_dict()


# --- databases -----------------------------------------------------------------------------


def _progress_printer(what: str) -> Callable[[int, int], None]:
    def show(done: int, total: int) -> None:
        end = "\n" if done >= total else ""
        print(f"\raerostat: {done}/{total} {what}", end=end, file=sys.stderr, flush=True)

    return show


def _progress(progress: Union[bool, Callable[[int, int], Any], None], what: str) -> Optional[Callable[[int, int], Any]]:
    if progress is True:
        return _progress_printer(what)
    if progress in (False, None):
        return None
    if not callable(progress):
        raise TypeError("progress must be True, False or a callable progress(done, total)")
    return progress


@_document
def build(
    path: Union[str, "os.PathLike[str]"] = "data/design.parquet",
    *,
    d_min_m: Optional[float] = None,
    d_max_m: float = 10.0,
    d_step_m: float = 0.01,
    length_samples: int = 101,
    wind_m_per_s: Any = None,
    wind_samples: int = 8,
    threads: Optional[int] = None,
    progress: Union[bool, Callable[[int, int], Any]] = False,
    **design: Unpack[Design],
) -> Dict[str, Any]:
    """Build a design database (``aerostat build``): the parallel sweep over diameter x
    normalised length u = L / L_max(D), written to Parquet atomically.

    Uses every core (or ``threads``) without holding the GIL. Ctrl-C (KeyboardInterrupt) stops
    it within a few diameters and leaves no file behind.

    Args:
        path: output Parquet file.
        d_min_m: smallest diameter [m] (default: the smallest that flies, rounded up to the
            step: 2.63 for Table 1).
        d_max_m: largest diameter [m].   d_step_m: diameter step [m].
        length_samples: samples of u in [0, 1] per diameter.
        wind_m_per_s: a wind axis (every cell at each reference speed [m/s]): a range ``(a, b)``
            of ``wind_samples`` speeds, a list of speeds, or the CLI's text.
        threads: worker threads (default: all cores).
        progress: True to print progress on stderr, or a callable ``progress(done, total)``
            (diameters), called from the calling thread.

    Returns:
        A dict: path, rows, failed, grounded, diameters, length_samples, d_min_m, d_max_m,
        d_step_m, wind_axis_m_per_s, build_seconds.
    """
    winds = None if wind_m_per_s is None else _winds(wind_m_per_s)
    return _native.build(
        os.fspath(path),
        _design(design),
        None if d_min_m is None else float(d_min_m),
        float(d_max_m),
        float(d_step_m),
        _whole(length_samples, "length_samples"),
        winds,
        _whole(wind_samples, "wind_samples"),
        None if threads is None else _whole(threads, "threads"),
        _progress(progress, "diameters"),
    )


def open(path: Union[str, "os.PathLike[str]"] = "data/design.parquet") -> "Database":  # noqa: A001
    """Open a design database (a Parquet file or a directory of shards) built by
    :func:`build` or ``aerostat build``. Its footer is checked; the answers use the parameters
    it was built with.

    Args:
        path: the database: a Parquet file or a directory of shards.

    Raises:
        DatabaseError: no database there, or a file that is not one.
    """
    return Database(path)


_LIMITS = ("max_stress_pa", "min_safety_factor", "max_diameter_m", "max_length_m")


def _limit(v: Optional[float], name: str) -> Optional[float]:
    if v is None:
        return None
    try:
        return float(v)
    except (TypeError, ValueError):
        raise TypeError(f"{name} = {v!r} is invalid: must be a number") from None


class Database:
    """A design database: inverse design (``query``, ``batch``) and, for a database with a
    wind axis, robust design over a wind range (``design``).

    Attributes:
        path: where it is.
        metadata: parameters, grid, build time and wind axis, as stored in its footer.
        wind_axis_m_per_s: the reference wind speeds of a wind-axis database (else None).
    """

    def __init__(self, path: Union[str, "os.PathLike[str]"] = "data/design.parquet"):
        self.path: str = os.fspath(path)
        self._db = _native.Database(self.path)
        self.metadata: Dict[str, Any] = self._db.metadata()
        self.wind_axis_m_per_s: Optional[List[float]] = self.metadata.get("wind_axis_m_per_s")

    def __repr__(self) -> str:
        grid = self.metadata.get("grid", {})
        axis = f", wind axis {self.wind_axis_m_per_s} m/s" if self.wind_axis_m_per_s else ""
        return (
            f"<aerostat.Database {self.path!r}: D {grid.get('d_min_m')}–{grid.get('d_max_m')} m "
            f"step {grid.get('d_step_m')} × {grid.get('length_samples')} lengths{axis}>"
        )

    def query(
        self,
        *,
        drift_m: Optional[float] = None,
        altitude_m: Optional[float] = None,
        diameter_m: Optional[float] = None,
        tether_length_m: Optional[float] = None,
        max_stress_pa: Optional[float] = None,
        min_safety_factor: Optional[float] = None,
        max_diameter_m: Optional[float] = None,
        max_length_m: Optional[float] = None,
        metric: str = "euclidean",
        wind_speed_m_per_s: Optional[float] = None,
    ) -> Result:
        """Inverse design (``aerostat query --json``): give two of drift_m X [m], altitude_m
        H [m above ground], diameter_m D [m], tether_length_m L [m]; get the other two — from
        the isolines of the database, refined on the model.

        Args:
            max_stress_pa, min_safety_factor, max_diameter_m, max_length_m: constraints [Pa],
                [-], [m], [m].
            metric: distance of the nearest design when none is exact, "euclidean" [m] or
                "relative" (each quantity relative to its target).
            wind_speed_m_per_s: the reference wind speed to answer at (a wind-axis database
                only; one of its speeds).

        Returns:
            ``summary``: status ("exact" or "nearest"), target; table ``solutions`` (main):
            diameter_m, tether_length_m, drift_m, altitude_m, distance_m, stresses, ….

        Raises:
            ValueError: not two targets, or a bad value. InfeasibleError: nothing within the
            constraints.
        """
        target = [_limit(v, n) for v, n in ((drift_m, "drift_m"), (altitude_m, "altitude_m"), (diameter_m, "diameter_m"), (tether_length_m, "tether_length_m"))]
        limits = [_limit(v, n) for v, n in zip((max_stress_pa, min_safety_factor, max_diameter_m, max_length_m), _LIMITS)]
        return _result(
            self._db.query_doc(target, limits, metric, _limit(wind_speed_m_per_s, "wind_speed_m_per_s")),
            "solutions",
        )

    def batch(
        self,
        targets: Any,
        *,
        max_stress_pa: Optional[float] = None,
        min_safety_factor: Optional[float] = None,
        max_diameter_m: Optional[float] = None,
        max_length_m: Optional[float] = None,
        metric: str = "euclidean",
        wind_speed_m_per_s: Optional[float] = None,
        progress: Union[bool, Callable[[int, int], Any]] = False,
        keep: Sequence[str] = (),
    ) -> Result:
        """Inverse design for every row of a target list (``aerostat batch --json``), in
        parallel, in input order. One bad row is that row's error; the rest still run.

        Args:
            targets: a pandas or polars DataFrame, a dict of columns, or the path of a CSV file,
                with columns drift_m, altitude_m, diameter_m, tether_length_m (two per row),
                optional id and per-row limits max_stress_pa, min_safety_factor, max_diameter_m,
                max_length_m; any other column is refused (as the CLI refuses it: a typo such as
                drift for drift_m would fail every row) unless named in ``keep``. Every column
                has as many rows.
            max_stress_pa, min_safety_factor, max_diameter_m, max_length_m: limits for rows
                that give none.
            metric, wind_speed_m_per_s: as in :meth:`query`.
            progress: True to print progress on stderr, or a callable ``progress(done, total)``.
            keep: the caller's own columns of ``targets`` to carry into the result, after the
                results' columns (a name that is also a result column gets ``input_`` before it).

        Returns:
            Table ``rows`` (main), one per target row: id, target_drift_m, …, status (exact,
            nearest, infeasible or error), diameter_m, tether_length_m, drift_m, altitude_m,
            distance_m, tension_top_n, stress_max_pa, safety_factor, refine_iterations,
            n_solutions, error — then the caller's other columns.

        Ctrl-C (KeyboardInterrupt) stops it within a chunk of rows.
        """
        header, rows, extras = _target_cells(targets, keep)
        limits = [_limit(v, n) for v, n in zip((max_stress_pa, min_safety_factor, max_diameter_m, max_length_m), _LIMITS)]
        result = _result(
            self._db.batch_doc(
                header,
                rows,
                limits,
                metric,
                _limit(wind_speed_m_per_s, "wind_speed_m_per_s"),
                _progress(progress, "rows"),
            ),
            "rows",
        )
        table = result.tables.setdefault("rows", {})
        for name, column in extras.items():
            key = name if name not in table else f"input_{name}"
            table[key] = column
        return result

    def design(
        self,
        *,
        wind_m_per_s: Optional[Tuple[float, float]] = None,
        min_altitude_m: Optional[float] = None,
        max_altitude_m: Optional[float] = None,
        min_drift_m: Optional[float] = None,
        max_drift_m: Optional[float] = None,
        max_stress_pa: Optional[float] = None,
        min_safety_factor: Optional[float] = None,
        max_diameter_m: Optional[float] = None,
        max_length_m: Optional[float] = None,
        min_east_m: Optional[float] = None,
        max_east_m: Optional[float] = None,
        min_north_m: Optional[float] = None,
        max_north_m: Optional[float] = None,
        allow_grounded: bool = False,
        objective: str = "diameter",
    ) -> Result:
        """Robust inverse design (``aerostat design --json``): the smallest balloon (or shortest
        tether) meeting every requirement at every wind speed of a range, seeded by this
        wind-axis database and refined on the model.

        Args:
            wind_m_per_s: the reference wind range ``(a, b)`` [m/s] (default: the database's
                axis, which must run from a to b).
            min_altitude_m, max_altitude_m: altitude bounds [m above ground] at every wind.
            min_drift_m, max_drift_m: drift bounds [m].
            max_stress_pa, min_safety_factor: tether stress [Pa] and safety factor [-] limits.
            max_diameter_m, max_length_m: the largest balloon and longest tether [m].
            min_east_m, max_east_m, min_north_m, max_north_m: the cleared box the balloon must
                stay in at every wind, east and north of the anchor [m] (negative: west, south).
            allow_grounded: accept a design whose tether grounds (L > L_max) at some wind.
            objective: "diameter" (smallest balloon, then shortest tether) or "length".

        Returns:
            ``summary``: status (feasible/infeasible), design (diameter_m, tether_length_m),
            winds_m_per_s; tables ``binding`` and ``worst`` (requirement, wind_speed_m_per_s,
            value, limit, margin) and ``envelope`` (main; the answer at 21 speeds).
        """
        if wind_m_per_s is None:
            if not self.wind_axis_m_per_s:
                raise ValueError(f"{self.path} has no wind axis: build one with aerostat.build(path, wind_m_per_s=(a, b))")
            lo, hi = self.wind_axis_m_per_s[0], self.wind_axis_m_per_s[-1]
        else:
            if not (isinstance(wind_m_per_s, (tuple, list)) and len(wind_m_per_s) == 2):
                raise TypeError(f"wind_m_per_s = {wind_m_per_s!r} is invalid: give a range (a, b) [m/s]")
            lo, hi = (float(_limit(v, "wind_m_per_s")) for v in wind_m_per_s)
        names = ("min_altitude_m", "max_altitude_m", "min_drift_m", "max_drift_m", "max_stress_pa", "min_safety_factor", "max_diameter_m", "max_length_m", "min_east_m", "max_east_m", "min_north_m", "max_north_m")
        values = (min_altitude_m, max_altitude_m, min_drift_m, max_drift_m, max_stress_pa, min_safety_factor, max_diameter_m, max_length_m, min_east_m, max_east_m, min_north_m, max_north_m)
        limits = [_limit(v, n) for v, n in zip(values, names)]
        return _result(self._db.design_doc(lo, hi, limits, _switch(allow_grounded, "allow_grounded"), objective), "envelope")

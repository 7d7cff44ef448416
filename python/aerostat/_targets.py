"""Target lists as the CLI reads them: a CSV file, a data frame, records or arrays, as CSV cells."""

from __future__ import annotations

import math
import os
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Mapping, Sequence, Tuple

import numpy as np

from . import _native

if TYPE_CHECKING:  # pragma: no cover
    pass

def _cell(v: Any) -> str:
    """A target-list cell as the CSV text the CLI would read (numbers exactly, missing empty)."""
    if v is None:
        return ""
    if isinstance(v, str):
        return v
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return "" if math.isnan(f) else repr(f)
    if type(v).__name__ in ("NAType", "NaTType"):
        return ""
    return str(v)


def _columns_of(targets: Any) -> Tuple[List[str], Callable[[str], list], Callable[[str], np.ndarray]]:
    """The column names of a DataFrame or dict of columns, their cells and their arrays."""
    if isinstance(targets, Mapping):
        names = [str(k) for k in targets]
        return names, lambda n: list(targets[n]), lambda n: np.asarray(targets[n])
    columns = getattr(targets, "columns", None)
    if columns is None:
        raise TypeError(
            f"targets: {type(targets).__name__} is not a target list: give a pandas or polars "
            "DataFrame, a dict of columns, or a CSV path"
        )
    labels = {str(c): c for c in columns}  # a pandas label need not be a string

    def cells(n: str) -> list:
        c = targets[labels[n]]
        return c.to_list() if hasattr(c, "to_list") else list(c)

    return list(labels), cells, lambda n: targets[labels[n]].to_numpy()


def _text_column(cells: List[str]) -> np.ndarray:
    """A CSV column kept for the caller: numbers when every non-empty cell is one."""
    try:
        values = [float(c) if c != "" else math.nan for c in cells]
    except ValueError:
        a = np.empty(len(cells), dtype=object)
        a[:] = cells
        return a
    if any(c == "" for c in cells):
        return np.ma.MaskedArray(np.array(values), mask=[c == "" for c in cells])
    return np.array(values)


def _refuse_unknown(names: List[str], known: set, keep: Sequence[str]) -> None:
    """The CLI's refusal of a column it does not know, unless the caller keeps it."""
    kept = [str(k) for k in keep]
    for k in kept:
        if k not in names:
            raise ValueError(f"keep: no column {k!r} in the targets (their columns: {', '.join(names)})")
    for n in names:
        if n not in known and n not in kept:
            raise ValueError(
                f'targets: unknown column "{n}" (known: {", ".join(_native.batch_columns())}; '
                f"keep=[{n!r}] carries a column of your own into the result)"
            )


def _target_cells(targets: Any, keep: Sequence[str] = ()) -> Tuple[List[str], List[List[str]], Dict[str, np.ndarray]]:
    """(header, rows of cells, the caller's kept columns) of a target list."""
    known = set(_native.batch_columns())
    if isinstance(keep, str):
        keep = [keep]
    if isinstance(targets, (str, os.PathLike)):
        header, rows = _native.read_csv_cells(os.fspath(targets))
        _refuse_unknown(header, known, keep)
        extras = {
            h: _text_column([r[k] if k < len(r) else "" for r in rows])
            for k, h in enumerate(header)
            if h not in known
        }
        return header, rows, extras
    names, cells, array = _columns_of(targets)
    _refuse_unknown(names, known, keep)
    lengths = {n: len(cells(n)) for n in names}
    if len(set(lengths.values())) > 1:
        raise ValueError(
            "targets: the columns have different lengths ("
            + ", ".join(f"{n}: {k}" for n, k in lengths.items())
            + "): every column needs one value per row"
        )
    used = [n for n in names if n in known]
    columns = [[_cell(v) for v in cells(n)] for n in used]
    n_rows = len(columns[0]) if columns else (len(cells(names[0])) if names else 0)
    rows = [list(r) for r in zip(*columns)] if columns else [[] for _ in range(n_rows)]
    extras = {n: array(n) for n in names if n not in known}
    return used, rows, extras

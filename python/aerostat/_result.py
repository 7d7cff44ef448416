"""The results the API returns: a document's values and its tables as NumPy columns."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Tuple

import numpy as np


if TYPE_CHECKING:  # pragma: no cover
    import pandas
    import polars

def _column(kind: str, data: Any, valid: Any) -> np.ndarray:
    """One column of a native table as a numpy array (a masked array where cells are missing)."""
    if kind == "f8":
        a = np.frombuffer(data, dtype="<f8")
    elif kind == "i8":
        a = np.frombuffer(data, dtype="<i8")
    elif kind == "b1":
        a = np.frombuffer(data, dtype=np.uint8).astype(bool)
    elif kind == "null":
        return np.ma.masked_all((data,), dtype=float)
    else:
        a = np.empty(len(data), dtype=object)
        a[:] = data
    if valid is not None:
        missing = np.frombuffer(valid, dtype=np.uint8) == 0
        return np.ma.MaskedArray(a, mask=missing)
    return a


def _table(native: Tuple[int, list]) -> Dict[str, np.ndarray]:
    _, columns = native
    return {name: _column(kind, data, valid) for name, kind, data, valid in columns}


def _plain(v: Any) -> Any:
    """A numpy scalar as the Python value (a masked one as None)."""
    if v is np.ma.masked:
        return None
    if isinstance(v, np.generic):
        return v.item()
    return v


class Result:
    """What a function returns: ``.summary`` (a dict of the answer's values) and its tables.

    Each table is a dict of columns (numpy arrays, one per field, named and in the order of the
    CLI's JSON; a column with missing cells is a masked array, never NaN), reachable as an
    attribute (``r.path``, ``r.nodes``, ``r.rows``, ``r.solutions``) or ``r.tables[name]``.
    ``to_pandas()`` / ``to_polars()`` turn a table into a DataFrame (missing cells as <NA> /
    null); ``to_dict()`` gives the CLI's JSON document as Python objects.
    """

    __slots__ = ("summary", "values", "main", "_native", "_tables")

    def __init__(self, values: Dict[str, Any], tables: Dict[str, Any], main: Optional[str]):
        #: The plain fields of the CLI's JSON document.
        self.values: Dict[str, Any] = values
        #: The answer's values: the document's ``summary`` when it has one, else its plain fields.
        self.summary: Dict[str, Any] = (
            values["summary"] if set(values) == {"summary"} and isinstance(values["summary"], dict) else values
        )
        #: The table ``to_pandas()`` / ``to_polars()`` convert by default.
        self.main: Optional[str] = main if main in tables else next(iter(tables), None)
        # the native tables, made numpy arrays on first use
        self._native = tables
        self._tables: Optional[Dict[str, Dict[str, np.ndarray]]] = None

    @property
    def tables(self) -> Dict[str, Dict[str, np.ndarray]]:
        """The tables, name -> {column name -> numpy array}."""
        if self._tables is None:
            self._tables = {k: _table(t) for k, t in self._native.items()}
        return self._tables

    def __getattr__(self, name: str) -> Dict[str, np.ndarray]:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self.tables[name]
        except KeyError:
            raise AttributeError(
                f"Result has no table {name!r} (tables: {', '.join(self.tables) or 'none'})"
            ) from None

    def __dir__(self) -> Iterable[str]:
        return list(super().__dir__()) + list(self.tables)

    def __repr__(self) -> str:
        shown = {k: v for k, v in self.summary.items() if not isinstance(v, (dict, list))}
        tables = ", ".join(f"{k}: {_rows(t)} rows" for k, t in self.tables.items())
        return f"<aerostat.Result {shown}{' | ' + tables if tables else ''}>"

    def _pick(self, table: Optional[str]) -> Dict[str, np.ndarray]:
        name = table or self.main
        if name is None or name not in self.tables:
            raise KeyError(f"no table {name!r} (tables: {', '.join(self.tables) or 'none'})")
        return self.tables[name]

    def records(self, table: Optional[str] = None) -> List[Dict[str, Any]]:
        """The rows of a table (default: the main one) as dicts, missing cells as None."""
        cols = self._pick(table)
        n = _rows(cols)
        return [{k: _plain(v[i]) for k, v in cols.items()} for i in range(n)]

    def to_dict(self) -> Dict[str, Any]:
        """The CLI's ``--json`` document: plain fields and every table as a list of row dicts."""
        out = dict(self.values)
        for name in self.tables:
            out[name] = self.records(name)
        return out

    def to_pandas(self, table: Optional[str] = None) -> "pandas.DataFrame":
        """A table (default: the main one) as a pandas DataFrame; missing cells are <NA>."""
        import pandas as pd

        data = {}
        for name, a in self._pick(table).items():
            if isinstance(a, np.ma.MaskedArray):
                mask = np.ma.getmaskarray(a).copy()
                raw = np.ma.getdata(a)
                if raw.dtype.kind == "f":
                    data[name] = pd.arrays.FloatingArray(raw.astype("f8"), mask)
                elif raw.dtype.kind == "i":
                    data[name] = pd.arrays.IntegerArray(raw.astype("i8"), mask)
                elif raw.dtype.kind == "b":
                    data[name] = pd.arrays.BooleanArray(raw.astype(bool), mask)
                else:
                    data[name] = pd.array([None if m else v for v, m in zip(raw, mask)], dtype=object)
            else:
                data[name] = a
        return pd.DataFrame(data)

    def to_polars(self, table: Optional[str] = None) -> "polars.DataFrame":
        """A table (default: the main one) as a polars DataFrame; missing cells are null."""
        import polars as pl

        series = []
        for name, a in self._pick(table).items():
            if isinstance(a, np.ma.MaskedArray):
                raw = np.ma.getdata(a)
                mask = np.ma.getmaskarray(a)
                if raw.dtype.kind in "fib":
                    series.append(pl.Series(name, raw).set(pl.Series(mask), None))
                else:
                    series.append(pl.Series(name, [None if m else v for v, m in zip(raw.tolist(), mask.tolist())]))
            elif a.dtype == object:
                series.append(pl.Series(name, a.tolist()))
            else:
                series.append(pl.Series(name, a))
        return pl.DataFrame(series)


def _rows(cols: Mapping[str, np.ndarray]) -> int:
    return len(next(iter(cols.values()))) if cols else 0


def _result(native: Tuple[Dict[str, Any], Dict[str, Any]], main: Optional[str] = None) -> Result:
    values, tables = native
    return Result(values, tables, main)



"""Files made to hurt, handed to Python's climate and availability design: the same reader as the
CLI's, so the same refusals — an error naming what is wrong, never a crash of the interpreter —
and pandas' own Parquet (snappy by default) read as it is written."""

from __future__ import annotations

import struct

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

import aerostat


def varint(n: int) -> bytes:
    out = b""
    while True:
        b, n = n & 0x7F, n >> 7
        if not n:
            return out + bytes([b])
        out += bytes([b | 0x80])


def deep_parquet(depth: int) -> bytes:
    """A footer of no rows whose schema nests `depth` groups (Thrift compact protocol)."""
    zz = lambda v: (v << 1) ^ (v >> 63)
    f = bytes([0x15]) + varint(zz(1))  # version
    n = depth + 1
    f += bytes([0x19, 0xFC]) + varint(n)  # schema: list<struct>, long form
    for k in range(n):
        if k == depth:
            f += bytes([0x15]) + varint(zz(1)) + bytes([0x25]) + varint(zz(1))
            f += bytes([0x18]) + varint(1) + b"a" + b"\x00"
        else:
            f += bytes([0x35]) + varint(zz(1)) if k else b""
            f += (bytes([0x18]) if k else bytes([0x48])) + varint(1) + b"g"
            f += bytes([0x15]) + varint(zz(1)) + b"\x00"
    f += bytes([0x16]) + varint(0)  # num_rows
    f += bytes([0x19, 0x0C])  # row_groups: empty
    f += b"\x00"
    return b"PAR1" + f + struct.pack("<I", len(f)) + b"PAR1"


@pytest.mark.parametrize("depth", [500, 1500])
def test_a_schema_nested_deep_is_an_error_not_a_crash(tmp_path, depth):
    path = tmp_path / "deep.parquet"
    path.write_bytes(deep_parquet(depth))
    with pytest.raises(ValueError, match="nested deeper than 8 levels"):
        aerostat.climate(5.0, 1000.0, profiles=str(path))


@pytest.mark.parametrize("rows", [10_000_000, 50_000_000])
def test_a_row_bomb_is_refused_from_its_footer(tmp_path, rows):
    path = tmp_path / "bomb.parquet"
    ids = pa.DictionaryArray.from_arrays(pa.array(np.zeros(rows, dtype=np.int32)), pa.array(["a"]))
    zeros = pa.array(np.zeros(rows))
    pq.write_table(
        pa.table({"profile_id": ids, "height_m": zeros, "speed_m_per_s": zeros}),
        path,
        compression="zstd",
    )
    with pytest.raises(ValueError, match=f"{rows} rows in a file of"):
        aerostat.climate(5.0, 1000.0, profiles=str(path))
    with pytest.raises(ValueError, match=f"{rows} rows in a file of"):
        aerostat.availability_design(0.5, profiles=str(path))


@pytest.mark.parametrize("compression", ["snappy", "gzip", "lz4", "zstd", None])
def test_pandas_parquet_reads_with_every_codec_it_writes(tmp_path, compression):
    frame = pd.DataFrame(
        {
            "profile_id": ["a"] * 3 + ["b"] * 3,
            "height_m": [0.0, 500.0, 1000.0] * 2,
            "speed_m_per_s": [3.0, 5.0, 8.0, 2.0, 4.0, 6.0],
        }
    )
    path = tmp_path / "long.parquet"
    frame.to_parquet(path, compression=compression)
    from_parquet = aerostat.climate(5.0, 1000.0, profiles=str(path))
    from_frame = aerostat.climate(5.0, 1000.0, profiles=frame)
    assert from_parquet.summary["summary"] == from_frame.summary["summary"]
    assert from_parquet.summary["summary"]["profiles"] == 2


def test_brotli_is_refused_by_name(tmp_path):
    path = tmp_path / "brotli.parquet"
    pd.DataFrame({"profile_id": ["a", "a"], "height_m": [0.0, 900.0], "speed_m_per_s": [3.0, 6.0]}).to_parquet(
        path, compression="brotli"
    )
    with pytest.raises(ValueError, match="compressed with brotli: aerostat reads"):
        aerostat.climate(5.0, 1000.0, profiles=str(path))


def test_weights_whose_sum_overflows_skip_their_profiles(tmp_path):
    frame = pd.DataFrame(
        {
            "profile_id": ["a", "a", "b", "b"],
            "height_m": [0.0, 1000.0] * 2,
            "speed_m_per_s": [3.0, 8.0] * 2,
            "weight": [1e308, 1e308, 1.0, 1.0],
        }
    )
    r = aerostat.climate(5.0, 1000.0, profiles=frame)
    assert r.summary["summary"]["weight_total"] == 1.0
    assert r.rows["reason"][0] == "weight = 1e308 is invalid: must be within [0, 1e9]"

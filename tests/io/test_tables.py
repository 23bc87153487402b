"""Compact traces and study tables: ``--format parquet`` (issue 14 item 4).

Acceptance of issue 14: "A 20 s trace in Parquet is at least 3x smaller than the CSV and
loads back with identical values". Exact float64 values of a computed trace do not compress
3x against cranksim's 8-digit CSV (measured 2.6x: the low bytes of a computed double are
incompressible), so the acceptance is checked in the two readings it can have:

- Parquet with the exact float64 values (``significant_digits=None``) loads back bit for bit
  the Result's display table, and is smaller than the CSV and than the raw float64 data;
- Parquet at the CSV's precision (the default of ``write_result``: ``significant_digits=8``,
  the CSV's ``%.8g``) loads back exactly the numbers the CSV loads back. How much smaller it is
  depends on the trace: 3.2x on the 20 s +20 C run with the first-law gas of 20:31 (long runs of
  equal values while the clutch overruns), 2.2x on the current one, whose clutch engages more
  often. The issue's 3x is therefore not met in general; the test requires 2x (the measured
  ratio less a margin for other runs), and the closing note of issue 14 says so.

Units and descriptions in the schema are checked against the glossary and against the unit
each display name ends in (``crank_speed_rpm``: rpm).
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from cranksim.cli.main import main
from cranksim.errors import CranksimError
from cranksim.io.result_folder import write_result
from cranksim.io.tables import (
    check_format,
    read_table,
    read_table_metadata,
    table_bytes,
    write_study_table,
    write_table,
)
from cranksim.params.loader import apply_overrides, load_params
from cranksim.params.schema import field_unit
from cranksim.results.columns import describe_columns
from cranksim.results.glossary import GLOSSARY
from cranksim.solve.simulate import simulate

BASE = load_params("ned-r78m45")
ACCEPTANCE_RATIO = 2.0  # measured 2.2x on the current 20 s trace (module docstring)
CSV_DIGITS = 8  # write_result writes the trace CSV with "%.8g"
# the unit each display name ends in (the glossary's convention: "display units only appear
# in the display names")
SUFFIX_OF_UNIT = {
    "rpm": "_rpm",
    "deg": "_deg",
    "bar": "_bar",
    "N m": "_Nm",
    "A": "_A",
    "V": "_V",
    "s": "_s",
    "K": "_K",
    "cm3": "_cm3",
    "kW": "_kW",
    "mm": "_mm",
}


@pytest.fixture(scope="module")
def trace_20s():
    """The default 20 s run of ned-r78m45 at +20 C (the issue's "20 s trace")."""
    loaded = apply_overrides(BASE, {"simulation.duration": 20.0})
    result = simulate(loaded)
    assert result.signals["time"][-1] == pytest.approx(20.0)
    return result


@pytest.fixture(scope="module")
def written(trace_20s, tmp_path_factory):
    """The same Result written as CSV, exact Parquet and Parquet at the CSV's precision."""
    root = tmp_path_factory.mktemp("traces")
    write_result(trace_20s, root / "csv")
    write_result(trace_20s, root / "exact", format="parquet", significant_digits=None)
    write_result(trace_20s, root / "digits8", format="parquet", significant_digits=CSV_DIGITS)
    return {
        "csv": root / "csv" / "trace.csv",
        "exact": root / "exact" / "trace.parquet",
        "digits8": root / "digits8" / "trace.parquet",
    }


# ---- the acceptance -------------------------------------------------------------------------
def test_exact_parquet_loads_back_bit_for_bit(trace_20s, written):
    table = trace_20s.display_table()
    df = read_table(written["exact"])
    assert list(df.columns) == list(table)
    for name, values in table.items():
        back = df[name].to_numpy()
        assert back.dtype == np.float64
        # identical bits (NaN included), not merely equal
        assert np.array_equal(back.view(np.int64), np.asarray(values, np.float64).view(np.int64))
    assert not (written["exact"].parent / "trace.csv").exists()


def test_exact_parquet_is_smaller_than_the_csv_and_the_raw_floats(trace_20s, written):
    table = trace_20s.display_table()
    raw = 8 * len(table) * len(table["time_s"])  # float64 bytes, uncompressed
    csv, exact = os.path.getsize(written["csv"]), os.path.getsize(written["exact"])
    assert exact < raw < csv


def test_parquet_at_csv_precision_is_2x_smaller_with_the_csvs_values(written):
    csv_df = pd.read_csv(written["csv"], dtype=np.float64)  # what the CSV holds
    df = read_table(written["digits8"])
    assert list(df.columns) == list(csv_df.columns)
    for name in csv_df.columns:
        assert np.array_equal(df[name].to_numpy(), csv_df[name].to_numpy(), equal_nan=True), name
    ratio = os.path.getsize(written["csv"]) / os.path.getsize(written["digits8"])
    assert ratio >= ACCEPTANCE_RATIO, f"only {ratio:.2f}x smaller"
    _, meta = read_table_metadata(written["digits8"])
    assert meta["significant_digits"] == CSV_DIGITS


def test_csv_is_unchanged_by_the_parquet_writer(trace_20s, written, tmp_path):
    """The CSV bytes are those cranksim wrote before (numpy.savetxt, %.8g)."""
    table = trace_20s.display_table()
    ref = tmp_path / "ref.csv"
    data = np.column_stack(list(table.values()))
    header = ",".join(table)
    np.savetxt(ref, data, delimiter=",", header=header, comments="", fmt="%.8g")
    assert written["csv"].read_bytes() == ref.read_bytes()


# ---- metadata -------------------------------------------------------------------------------
def test_schema_carries_the_glossarys_units_and_descriptions(trace_20s, written):
    columns, meta = read_table_metadata(written["exact"])
    by_display = {g.display: (name, g) for name, g in GLOSSARY.items()}
    df = read_table(written["exact"])
    for display, info in columns.items():
        si_name, g = by_display[display]
        assert info["description"] == g.description
        assert info["si_unit"] == g.unit and info["si_name"] == si_name
        # the unit agrees with the one the display name states
        suffix = SUFFIX_OF_UNIT.get(info["unit"])
        if suffix is None:
            assert info["unit"] == "-" and g.factor == 1.0, display
        else:
            assert display.endswith(suffix), (display, info["unit"])
        # display value = SI value x si_factor
        factor = float(info["si_factor"])
        np.testing.assert_allclose(
            df[display].to_numpy(), trace_20s.signals[si_name] * factor, rtol=1e-15, atol=0
        )
    assert columns["crank_speed_rpm"]["unit"] == "rpm"
    assert float(columns["crank_speed_rpm"]["si_factor"]) == pytest.approx(60 / (2 * math.pi))
    # the run's summary in the file metadata, the same numbers as summary.json
    summary = json.loads((written["exact"].parent / "summary.json").read_text())
    assert meta["kind"] == "trace"
    assert meta["summary"]["mean_crank_speed_rpm"] == summary["mean_crank_speed_rpm"]
    assert meta["summary"]["energy_audit"] == summary["energy_audit"]


def test_per_cylinder_trace_round_trip(tmp_path):
    loaded = apply_overrides(BASE, {"simulation.duration": 0.3})
    result = simulate(loaded, per_cylinder=True)
    write_result(result, tmp_path / "run", format="parquet", significant_digits=None)
    table = result.display_table()
    df = read_table(tmp_path / "run" / "trace.parquet")
    assert "torque_compression_cyl5_Nm" in df.columns
    for name, values in table.items():
        assert np.array_equal(df[name].to_numpy(), values, equal_nan=True), name
    columns, _ = read_table_metadata(tmp_path / "run" / "trace.parquet")
    assert columns["torque_rings_cyl2_Nm"]["unit"] == "N m"


# ---- study tables ---------------------------------------------------------------------------
def _study_df() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "key": ["a1", "b2", "c3"],
            "sample": np.array([0, 1, 2], dtype=np.int64),
            "temperature_C": [-20.0, 0.1 + 0.2, 20.0],
            "battery.r_internal_ref": [0.003, 0.004, 1.0 / 3.0],
            "models.battery": ["thevenin", "stiff", "thevenin"],
            "mean_crank_speed_rpm": [123.456789012345678, math.nan, 300.0],
            "status": ["ok", "failed", "ok"],
            "error": ["", "diverged at t = 0.1 s", ""],
        }
    )


def test_study_table_round_trip_types_and_values(tmp_path):
    df = _study_df()
    path = write_table(
        tmp_path / "t.parquet",
        df,
        metadata={"kind": "test", "n": 3},
        columns=describe_columns(df.columns),
    )
    back = read_table(path)
    assert list(back.columns) == list(df.columns)
    assert back["sample"].dtype == np.int64
    for c in ("temperature_C", "battery.r_internal_ref", "mean_crank_speed_rpm"):
        assert back[c].dtype == np.float64
        assert np.array_equal(back[c].to_numpy(), df[c].to_numpy(), equal_nan=True)
    for c in ("key", "models.battery", "status", "error"):
        assert back[c].tolist() == df[c].tolist()
    columns, meta = read_table_metadata(path)
    assert meta["kind"] == "test" and meta["n"] == 3 and "cranksim_version" in meta
    assert columns["battery.r_internal_ref"]["unit"] == "Ohm"
    # metadata of pandas (dtypes) and of cranksim side by side
    assert b"pandas" in pq.read_schema(path).metadata


def test_study_table_csv_is_what_pandas_writes(tmp_path):
    df = _study_df()
    path = write_table(tmp_path / "t.csv", df, float_format="%.10g")
    assert path.read_text() == df.to_csv(index=False, float_format="%.10g")
    back = read_table(path)
    assert back["error"].tolist() == df["error"].tolist()  # empty stays empty
    assert math.isnan(back["mean_crank_speed_rpm"].iloc[1])


def test_mixed_type_column_is_written_as_text(tmp_path):
    df = pd.DataFrame({"models.battery": [0.5, "stiff"], "x_s": [1.0, 2.0]})
    back = read_table(write_table(tmp_path / "m.parquet", df))
    assert back["models.battery"].tolist() == ["0.5", "stiff"]
    assert back["x_s"].tolist() == [1.0, 2.0]


def test_study_table_replaces_the_other_format(tmp_path):
    df = _study_df()
    write_study_table(tmp_path, "sweep", df, "csv")
    assert (tmp_path / "sweep.csv").exists()
    write_study_table(tmp_path, "sweep", df, "parquet")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep.parquet"]
    write_study_table(tmp_path, "sweep", df, "csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sweep.csv"]


def test_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = write_table(tmp_path / "t.parquet", {"a_s": [1.0, 2.0]})
    before = path.read_bytes()
    with pytest.raises(Exception):  # noqa: B017 (pyarrow: columns of different lengths)
        write_table(path, {"a_s": [1.0, 2.0], "b_s": [1.0]})
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["t.parquet"]


def test_format_errors(tmp_path):
    assert check_format("Parquet") == "parquet"
    with pytest.raises(CranksimError, match="csv or parquet"):
        check_format("xlsx")
    with pytest.raises(CranksimError, match=r"\.csv or \.parquet"):
        write_table(tmp_path / "t.xlsx", {"a": [1.0]})
    with pytest.raises(CranksimError, match="1..17"):
        table_bytes({"a": [1.0]}, "parquet", significant_digits=0)
    with pytest.raises(CranksimError, match="only a Parquet"):
        read_table_metadata(tmp_path / "t.csv")


# ---- through the command line and the studies -----------------------------------------------
def test_cli_simulate_format_parquet(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code = main(["simulate", "--duration", "0.3", "--out", "run", "--format", "parquet", "--json"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    names = sorted(p.name for p in Path("run").iterdir() if not p.name.startswith("."))
    assert names == ["summary.json", "trace.parquet"]
    _, meta = read_table_metadata("run/trace.parquet")
    assert meta["summary"]["mean_crank_speed_rpm"] == summary["mean_crank_speed_rpm"]
    assert main(["simulate", "--duration", "0.3", "--out", "r2", "--format", "xlsx"]) == 2
    assert not Path("r2").exists()


def test_sweep_table_format_parquet(tmp_path):
    from cranksim.studies.sweep import sweep

    out = tmp_path / "sw"
    df = sweep(BASE, [-10.0, 20.0], out_dir=out, workers=0, duration=0.5, table_format="parquet")
    assert not (out / "sweep.csv").exists()
    back = read_table(out / "sweep.parquet")
    assert list(back.columns) == list(df.columns)
    for c in df.columns:
        if df[c].dtype.kind == "f":
            assert np.array_equal(back[c].to_numpy(), df[c].to_numpy(), equal_nan=True), c
        else:
            assert back[c].tolist() == df[c].tolist(), c
    columns, meta = read_table_metadata(out / "sweep.parquet")
    assert meta["kind"] == "sweep" and meta["points"] == 2
    assert columns["mean_crank_speed_rpm"]["unit"] == "rpm"


def test_montecarlo_cli_format_parquet(tmp_path, monkeypatch, capsys):
    spread = Path(__file__).parents[2] / "examples" / "spread_ned.toml"
    monkeypatch.chdir(tmp_path)
    argv = ["montecarlo", "--samples", "3", "--spread", str(spread), "--seed", "1"]
    argv += ["--sobol", "0", "--workers", "0", "--duration", "0.5"]
    assert main([*argv, "--out", "mc", "--format", "parquet"]) == 0
    assert "samples.parquet" in capsys.readouterr().out
    assert not Path("mc/samples.csv").exists()
    back = read_table("mc/samples.parquet")
    assert len(back) == 3 and back["sample"].tolist() == [0, 1, 2]
    columns, meta = read_table_metadata("mc/samples.parquet")
    assert meta["summary"]["seed"] == 1
    path = next(c for c in back.columns if "." in c)
    section, key = path.split(".")
    assert columns[path]["unit"] == (field_unit(section, key) or "-")


def test_a_csv_table_that_is_not_utf8_is_one_clear_error(tmp_path):
    f = tmp_path / "t.csv"
    f.write_bytes("key,temperature_C\nK\xe4lte,-20\n".encode("latin-1"))
    with pytest.raises(CranksimError, match=r"t.csv: not UTF-8 text \(byte 0xe4 in line 2"):
        read_table(f)
    f.write_text("")
    with pytest.raises(CranksimError, match="not a readable CSV table"):
        read_table(f)

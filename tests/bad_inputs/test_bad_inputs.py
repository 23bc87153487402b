"""The bad-input corpus of issue 12 (input half) and issue 9 item 4.

Every case runs the command line in-process (``cranksim.cli.main.main``) and expects: exit
code 2, no traceback, exactly one ``cranksim: error:`` message on stderr, and that message
naming the file or the option, the field, and what is allowed (the ``expected`` fragments
of each case, taken from the issue's wording of what a user must be told). The files are
built from the built-in set ``ned-r78m45`` with one line changed, so each case isolates one
problem; the expected fragments are independent of the implementation's phrasing only as
far as the issue asks (the file name, the field path, the allowed range or type).
"""

from __future__ import annotations

import os
import re
import stat
from importlib import resources
from pathlib import Path

import pytest

from cranksim.cli.main import main

BASE = (resources.files("cranksim.params") / "sets" / "ned-r78m45.toml").read_text("utf-8")


def with_line(key: str, line: str, text: str = BASE) -> str:
    """``text`` with the (first) line defining ``key`` replaced by ``line``."""
    new, n = re.subn(rf"(?m)^{re.escape(key)} = .*$", line.replace("\\", "\\\\"), text, count=1)
    assert n == 1, key
    return new


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def assert_one_error(code: int, out: str, err: str, expected: list[str]) -> None:
    assert code == 2, (code, err)
    assert "Traceback" not in err and "Traceback" not in out
    assert err.count("cranksim: error:") == 1, err
    for text in expected:
        assert text in err, (text, err)


# ---------------------------------------------------------------- parameter files
# (name, file text, expected fragments besides the file name)
TEXT_CASES = {
    "unit not a string": (
        with_line("bore", "bore = { value = 0.081, unit = 5 }"),
        ["engine.bore", "unit = 5", "must be a string"],
    ),
    "status not a string": (
        with_line("bore", 'bore = { value = 0.081, status = ["given"] }'),
        ["engine.bore", "status", "must be a string"],
    ),
    "unit disagrees with the field": (
        with_line("bore", 'bore = { value = 81.0, unit = "mm" }'),
        ["engine.bore", "'mm'", "'m'"],
    ),
    "bore as a string": (
        with_line("bore", 'bore = "0.081"'),
        ["engine.bore", "a string given", "a number [m]", "without quotes"],
    ),
    "cylinders as a float": (
        with_line("cylinders", "cylinders = 5.0"),
        ["engine.cylinders", "an integer"],
    ),
    "enabled as a string": (
        with_line("enabled", 'enabled = "yes"'),
        ["solenoid.enabled", "true or false"],
    ),
    "planetary_efficiency as a boolean": (
        with_line("planetary_efficiency", "planetary_efficiency = true"),
        ["gear.planetary_efficiency", "a boolean given", "a number"],
    ),
    "scale_rings as a boolean": (
        BASE.replace("[engine]\n", "[engine]\nscale_rings = false\n", 1),
        ["engine.scale_rings", "a boolean given", "a number"],
    ),
    "NaN in ring tensions": (
        with_line("ring_tensions", "ring_tensions = [75.4, nan, 201.1]"),
        ["engine.ring_tensions[1]", "finite"],
    ),
    "inf in ring widths": (
        with_line("ring_widths", "ring_widths = [0.00225, inf, 0.00275]"),
        ["engine.ring_widths[1]", "finite"],
    ),
    "NaN in valve coefficients": (
        with_line(
            "valve_torque_coefficients",
            "valve_torque_coefficients = [0.2484, 20.99, nan, -403.85, 548.71, -216.93]",
        ),
        ["engine.valve_torque_coefficients[2]", "finite"],
    ),
    "valve events out of range": (
        with_line("valve_events", "valve_events = [-100, 1e9]"),
        ["engine.valve_events[0]", "engine.valve_events[1]", "each element", "12.5664"],
    ),
    "ring width out of range": (
        with_line("ring_widths", "ring_widths = [0.00225, 0.5, 0.00275]"),
        ["engine.ring_widths[1]", "each element <= 0.02 [m]"],
    ),
    "negative inertia (non-physical)": (
        with_line("inertia", "inertia = -0.3"),  # the first inertia is the starter's
        ["starter.inertia", "greater than 0"],
    ),
    "deeply nested arrays": (
        BASE + "\n[meta2]\nx = " + "[" * 5000 + "]" * 5000 + "\n",
        ["nested too deeply"],
    ),
    "deeply nested inline tables": (
        BASE + "\nx = " + "{a = " * 3000 + "1" + "}" * 3000 + "\n",
        ["nested too deeply"],
    ),
    "nesting over the limit": (
        BASE.replace("[meta]", "[meta]\ndeep = [[[[[[[[[[1]]]]]]]]]]", 1),
        ["nested 12 levels deep", "at most 8"],  # the document, [meta] and 10 arrays
    ),
    "5000-digit integer": (
        with_line("cylinders", "cylinders = " + "9" * 5000),
        ["engine.cylinders: a 5000-digit number", "at most 4300 digits"],  # issue 23
    ),
    "malformed TOML": (BASE + "\nbore = = 1\n", ["malformed TOML"]),
}

BYTE_CASES = {
    "Latin-1": (
        with_line("bore", 'bore = { value = 0.081, source = "Ø 81 mm, Müller" }').encode("latin-1"),
        ["not UTF-8", "save the file as UTF-8"],
    ),
    "UTF-16": (BASE.encode("utf-16"), ["UTF-16", "save it as UTF-8"]),
    "binary garbage": (bytes(range(256)) * 40, ["binary data", "UTF-8"]),
}


@pytest.mark.parametrize("case", sorted(TEXT_CASES))
def test_bad_parameter_file(tmp_path, capsys, case):
    text, expected = TEXT_CASES[case]
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    for argv in (["params", "check", str(path)], ["characteristic", "--params", str(path)]):
        assert_one_error(*run(capsys, *argv), [str(path), *expected])


@pytest.mark.parametrize("case", sorted(BYTE_CASES))
def test_bad_parameter_bytes(tmp_path, capsys, case):
    data, expected = BYTE_CASES[case]
    for name in ("bad.toml", "spread.toml"):
        path = tmp_path / name
        path.write_bytes(data)
    assert_one_error(
        *run(capsys, "params", "check", str(tmp_path / "bad.toml")),
        [str(tmp_path / "bad.toml"), *expected],
    )
    spread = tmp_path / "spread.toml"
    assert_one_error(
        *run(capsys, "montecarlo", "--samples", "4", "--spread", str(spread)),
        [str(spread), *expected],
    )


def test_all_problems_reported_together(tmp_path, capsys):
    text = with_line("bore", 'bore = "0.081"')
    text = with_line("cylinders", "cylinders = 5.0", text)
    text = with_line("ring_tensions", "ring_tensions = [75.4, nan, 201.1]", text)
    path = tmp_path / "three.toml"
    path.write_text(text)
    code, out, err = run(capsys, "params", "check", str(path))
    assert_one_error(code, out, err, [f"3 problems in {path}", "engine.bore", "engine.cylinders"])
    assert "engine.ring_tensions[1]" in err


def test_utf8_bom_is_read(tmp_path, capsys):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + BASE.encode("utf-8"))
    code, out, err = run(capsys, "params", "check", str(path))
    assert code == 0, err
    assert "ok" in out


# ---------------------------------------------------------------- files that are not files
def test_fifo_is_refused_without_waiting(tmp_path, capsys):
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    assert_one_error(
        *run(capsys, "params", "check", str(fifo)), [str(fifo), "FIFO", "regular file"]
    )


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero")
def test_endless_device_is_refused(capsys):
    assert_one_error(
        *run(capsys, "simulate", "--params", "/dev/zero"), ["/dev/zero", "device", "regular file"]
    )


def test_folder_is_refused(tmp_path, capsys):
    folder = tmp_path / "dir.toml"
    folder.mkdir()
    assert_one_error(*run(capsys, "params", "check", str(folder)), [str(folder), "folder"])


def test_size_limit(tmp_path, capsys):
    from cranksim.io.files import MAX_TOML_BYTES

    path = tmp_path / "huge.toml"
    path.write_text(BASE + "\n#" + "x" * MAX_TOML_BYTES)
    assert_one_error(*run(capsys, "params", "check", str(path)), [str(path), "at most 4.0 MB"])


# ---------------------------------------------------------------- ranges (issue 9 item 4)
GENERAL_PMDC = [
    "--set",
    "starter.kt_load_ref=0.6366198",
    "--set",
    "starter.kt_no_load_ref=0.6366198",
    "--set",
    "starter.inductance=0.0015",
    "--set",
    "starter.inertia=0.3",
]


def test_general_pmdc_machine_runs_with_warnings(capsys):
    import json

    code, out, err = run(capsys, "characteristic", "--params", "r78m45-bench", *GENERAL_PMDC)
    assert code == 0, err
    assert "milli" not in err
    for key in ("kt_load_ref", "kt_no_load_ref", "inductance", "inertia"):
        assert (
            f"cranksim: warning: built-in set 'r78m45-bench' with overrides: starter.{key}" in err
        )
    assert "typical range 1e-06 .. 0.001 H" in err
    code, out, err = run(
        capsys, "characteristic", "--params", "r78m45-bench", *GENERAL_PMDC, "--json"
    )
    assert code == 0
    json.loads(out)  # stdout stays pure JSON; the warnings are on stderr
    assert err.count("cranksim: warning:") == 4


def test_strict_check_turns_warnings_into_errors(tmp_path, capsys):
    path = tmp_path / "pmdc.toml"
    path.write_text(with_line("inductance", "inductance = 0.0015"))
    code, out, err = run(capsys, "params", "check", str(path))
    assert code == 0 and "1 warnings" in out and "starter.inductance" in err
    assert_one_error(
        *run(capsys, "params", "check", str(path), "--strict"),
        [str(path), "starter.inductance = 0.0015 H", "typical range", "--strict"],
    )


# ---------------------------------------------------------------- options
OPTION_CASES = {
    "--set with no path": (["simulate", "--set", "=1"], ["--set '=1'", "section.key=value"]),
    "--set with no value": (
        ["simulate", "--set", "engine.bore="],
        ["--set 'engine.bore='", "no value"],
    ),
    "negative exponent time step": (
        ["simulate", "--time-step", "-1e-3"],
        ["simulation.time_step = -0.001", "allowed: 1e-06 <= value <= 0.005 [s]"],
    ),
    "negative exponent temperature": (
        ["simulate", "--temperature", "-1e3", "--duration", "0.5"],
        ["-1000", "-30"],
    ),
    "trace too large": (
        ["simulate", "--duration", "120", "--time-step", "1e-6"],
        ["120 s run", "GiB", "--record-every", "--time-step", "--duration"],
    ),
    "montecarlo samples too many": (
        ["montecarlo", "--samples", "1000000000000", "--spread", "x.toml"],
        ["1,000,000,000,000 runs", "GiB", "fewer samples", "--scheduler"],
    ),
    "montecarlo temperature outside the model": (
        ["montecarlo", "--samples", "10", "--spread", "x.toml", "--temperature", "-40"],
        ["--temperature -40", "-30 .. +90 degC"],
    ),
    "characteristic plot into a folder": (
        ["characteristic", "--plot", "{tmp}"],
        ["--plot {tmp}", "is a folder", ".png"],
    ),
    "characteristic plot not png": (
        ["characteristic", "--plot", "{tmp}/curve.pdf"],
        ["--plot {tmp}/curve.pdf", ".png"],
    ),
}


@pytest.mark.parametrize("case", sorted(OPTION_CASES))
def test_bad_option(tmp_path, capsys, case):
    argv, expected = OPTION_CASES[case]
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    expected = [e.replace("{tmp}", str(tmp_path)) for e in expected]
    code, out, err = run(capsys, *argv)
    assert "expected one argument" not in err
    assert_one_error(code, out, err, expected)


# ---------------------------------------------------------------- spread files
SPREAD = """
temperature_C = {t}
min_speed_rpm = 100
[spread."battery.r_internal_ref"]
distribution = "normal"
relative_sd = 0.1
"""


@pytest.mark.parametrize("t", ["-40", "95", "-50", "110"])
def test_spread_temperature_is_the_models_range(tmp_path, capsys, t):
    path = tmp_path / "s.toml"
    path.write_text(SPREAD.format(t=t))
    assert_one_error(
        *run(capsys, "montecarlo", "--samples", "4", "--spread", str(path)),
        [str(path), f"temperature_C = {float(t)!r}", "-30 .. +90 degC"],
    )


# ---------------------------------------------------------------- measurements
def measurement_csv(
    path: Path,
    *,
    seconds: float = 3.0,
    rate: float = 1000.0,
    speed_unit="rpm",
    head: str = "",
    temperature: bool = True,
) -> Path:
    """A plausible cranking record: inrush, then 200 rpm (20.9 rad/s) with a 5-cylinder
    ripple, 250 A; the speed written in ``speed_unit`` units under an rpm header."""
    import numpy as np

    t = np.arange(0.0, seconds, 1.0 / rate)
    rpm = 200.0 * (1 - np.exp(-t / 0.1)) * (1 + 0.1 * np.sin(2 * np.pi * 8 * t))
    speed = rpm if speed_unit == "rpm" else rpm * 2 * np.pi / 60
    cur = 250.0 + 600.0 * np.exp(-t / 0.05)
    cur[0] = 0.0
    lines = [head] if head else []
    lines.append("time_s,crank_speed_rpm,current_A" + (",temperature_C" if temperature else ""))
    for k in range(len(t)):
        row = f"{t[k]:.4f},{speed[k]:.3f},{cur[k]:.2f}" + (",-19" if temperature else "")
        lines.append(row)
    path.write_text("\n".join(lines) + "\n")
    return path


def test_rad_s_under_rpm_header(tmp_path, capsys):
    path = measurement_csv(tmp_path / "m.csv", speed_unit="rad/s")
    assert_one_error(
        *run(capsys, "compare", "--measurement", str(path)),
        [str(path), "column 'crank_speed_rpm'", "rad/s", "--units crank_speed=rad/s"],
    )


def test_plausible_rpm_record_passes_the_speed_check(tmp_path):
    from cranksim.io.measurement import read_measurement

    m = read_measurement(measurement_csv(tmp_path / "m.csv"))
    assert m.crank_speed.max() * 60 / (2 * 3.141592653589793) > 150


def test_recording_longer_than_120_s(tmp_path, capsys):
    path = measurement_csv(tmp_path / "long.csv", seconds=130.0, rate=20.0)
    assert_one_error(
        *run(capsys, "compare", "--measurement", str(path)),
        [
            str(path),
            "129.9 s",
            "120 s",
            "--duration",
        ],  # last sample 129.95 s, less the alignment shift
    )


def test_temperature_line_above_the_table_is_read(tmp_path):
    from cranksim.io.measurement import read_measurement

    path = measurement_csv(tmp_path / "m.csv", head="temperature_C = -19", temperature=False)
    m = read_measurement(path)
    assert m.temperature == pytest.approx(254.15)  # -19 C + 273.15 K (definition of degC)
    assert "row 1" in m.temperature_source


@pytest.mark.parametrize(
    "data, expected",
    [
        (b"\x00\x01\x02binary" * 100, ["binary data"]),
        ("time_s,crank_speed_rpm\n".encode("utf-16-le"), ["binary data"]),  # no BOM
    ],
)
def test_bad_measurement_bytes(tmp_path, capsys, data, expected):
    path = tmp_path / "m.csv"
    path.write_bytes(data)
    assert_one_error(*run(capsys, "compare", "--measurement", str(path)), [str(path), *expected])


def test_measurement_fifo(tmp_path, capsys):
    fifo = tmp_path / "m.csv"
    os.mkfifo(fifo)
    assert_one_error(*run(capsys, "compare", "--measurement", str(fifo)), [str(fifo), "FIFO"])


def test_utf16_measurement_with_bom_is_read(tmp_path):
    from cranksim.io.measurement import read_measurement

    src = measurement_csv(tmp_path / "m.csv")
    path = tmp_path / "u16.csv"
    path.write_bytes(src.read_text().encode("utf-16"))  # Excel's "Unicode text"
    a, b = read_measurement(src), read_measurement(path)
    assert (a.crank_speed == b.crank_speed).all() and a.temperature == b.temperature


def test_fast_and_row_by_row_readers_agree(tmp_path):
    """The column-wise reader (plain block) and the row-by-row reader (a comment line in
    the table forces it) give the same arrays and row numbers."""
    from cranksim.io.measurement import read_measurement

    plain = measurement_csv(tmp_path / "plain.csv")
    lines = plain.read_text().splitlines()
    commented = tmp_path / "commented.csv"
    commented.write_text("\n".join(lines[:-1] + ["# a note", lines[-1]]) + "\n")
    a, b = read_measurement(plain), read_measurement(commented)
    assert (a.time == b.time).all() and (a.current == b.current).all()
    assert (a.rows[:-1] == b.rows[:-1]).all() and b.rows[-1] == a.rows[-1] + 1


# ---------------------------------------------------------------- conflicting settings
def test_conflicting_settings_are_named(capsys):
    code, out, err = run(
        capsys,
        "simulate",
        "--duration",
        "0.2",
        "--stiff-source",
        "--set",
        "models.battery=thesis",
        "--temperature",
        "-10",
        "--set",
        "conditions.temperature=250.0",
        "--set",
        "engine.bore=0.081",
        "--set",
        "engine.bore=0.082",
        "--json",
    )
    assert code == 0, err
    assert "--stiff-source and --set models.battery=thesis both set models.battery; " in err
    assert "--stiff-source wins" in err
    assert "--temperature and --set conditions.temperature=250.0" in err
    assert "--temperature wins" in err
    assert "engine.bore is set 2 times (0.081, 0.082); the last, 0.082, wins" in err


def test_conflicting_temperature_in_characteristic(capsys):
    code, out, err = run(
        capsys, "characteristic", "--temperature", "0", "--set", "conditions.temperature=250.0"
    )
    assert code == 0, err
    assert "--temperature wins" in err

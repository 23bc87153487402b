"""The command line as a whole: the entry point, ``--help`` by group, usage errors, exit
codes (moved from tests/test_cli.py, every check kept, and the new vocabulary's checks)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from cranksim.cli import validate
from tests.cli.helpers import assert_one_error, run


def test_entry_point_subprocess():
    """``python -m cranksim`` is the real command (the console script calls the same main)."""
    proc = subprocess.run(
        [sys.executable, "-m", "cranksim", "characteristic", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    doc = json.loads(proc.stdout)
    assert doc["temperature_C"] == 20.0 and len(doc["rows"]) == 5


def test_usage_error_exit_2(capsys):
    code, out, err = run(capsys, "characteristic", "--temperature", "warm")
    assert code == 2
    assert "warm" in err and "Traceback" not in err
    code, _, err = run(capsys, "no-such-command")
    assert code == 2


def test_help_exit_0(capsys):
    code, out, _ = run(capsys, "--help")
    assert code == 0 and "simulate" in out


def test_keyboard_interrupt_exit_130(capsys, monkeypatch):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(validate, "run", interrupted)
    code, out, err = run(capsys, "validate")
    assert code == 130
    assert err.strip() == "cranksim: interrupted"
    assert "Traceback" not in err


# ---- the commands, by group --------------------------------------------------------------------
def _commands():
    from cranksim.cli.main import build_parser, command_groups

    return [name for group in command_groups(build_parser()).values() for name, _ in group]


COMMANDS = _commands()
PARAMS_ACTIONS = ["list", "show", "new", "diff", "check"]


def test_help_lists_the_commands_by_group_in_registration_order(capsys):
    from cranksim.cli.main import GROUPS

    code, out, _ = run(capsys, "--help")
    assert code == 0
    headings = [out.index(f"\n{title}:\n") for title in GROUPS.values()]
    assert headings == sorted(headings)  # run, studies, parameters, outputs and interfaces
    run_part = out[headings[0] : headings[1]]
    assert "simulate" in run_part and "start" in run_part and "sweep" not in run_part
    where = [out.index(f"\n  {name} ") for name in COMMANDS]
    assert where == sorted(where)
    assert out.index("\noptions:\n") > headings[-1]  # the commands first
    assert set(COMMANDS) >= {"simulate", "start", "sweep", "limit", "size", "params", "fmu"}


def test_every_command_has_its_help(capsys):
    for argv in [[c] for c in COMMANDS] + [["params", a] for a in PARAMS_ACTIONS]:
        code, out, err = run(capsys, *argv, "--help")
        assert code == 0 and err == "", argv
        assert out.startswith(f"usage: cranksim {' '.join(argv)} "), (argv, out[:80])


def test_a_command_is_one_line(capsys, monkeypatch):
    """A module with add/run and its line in COMMANDS is a command: run is its handler."""
    import types

    from cranksim.cli import main as cli

    fake = types.ModuleType("cranksim.cli._fake")
    fake.add = lambda sub: sub.add_parser("fake", help="a command of one line")
    fake.run = lambda args: 7
    monkeypatch.setitem(sys.modules, "cranksim.cli._fake", fake)
    monkeypatch.setattr(cli, "COMMANDS", (*cli.COMMANDS, ("_fake", "run")))
    assert run(capsys, "fake")[0] == 7
    code, out, _ = run(capsys, "--help")
    assert out.index("  fake ") < out.index("\nstudies")  # listed in its group


def _subprocess(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)


def test_help_loads_no_numpy():
    proc = _subprocess(
        "import sys; from cranksim.cli.main import main; main(['--help']);"
        "sys.stderr.write(repr(sorted(m for m in ('numpy', 'pydantic') if m in sys.modules)))"
    )
    assert proc.returncode == 0 and proc.stderr == "[]", proc.stderr


def test_simulate_loads_only_what_it_needs():
    """The start-up time (issue 23): no pandas, matplotlib, Dask, SALib or tqdm for a run."""
    heavy = ("pandas", "matplotlib", "dask", "distributed", "SALib", "tqdm", "pyarrow")
    proc = _subprocess(
        "import sys; from cranksim.cli.main import main;"
        "code = main(['simulate', '--duration', '0.2', '--json']);"
        f"sys.stderr.write(repr((code, sorted(m for m in {heavy!r} if m in sys.modules))))"
    )
    assert proc.stderr.strip() == "(0, [])", proc.stderr
    json.loads(proc.stdout)


# ---- --json: one object on stdout, nothing else ------------------------------------------------
@pytest.mark.parametrize(
    "argv",
    [
        ["characteristic"],
        ["validate"],
        ["simulate", "--duration", "0.2"],
        ["start", "--temperature", "20"],
        ["compression-test", "--duration", "1"],
        ["params", "show", "r78m45-bench"],
        ["params", "diff", "ned-r78m45", "ned-r78m45-improved"],
        ["sweep", "--temperature", "20", "--duration", "0.2", "--workers", "0"],
        ["limit", "--min-speed", "10000", "--duration", "0.3", "--t-low", "10", "--t-high", "20"],
    ],
)
def test_json_is_one_object_and_nothing_else(capsys, argv):
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    doc = json.loads(out)  # raises if stdout holds anything but one JSON document
    assert isinstance(doc, dict) and out.strip().startswith("{") and out.strip().endswith("}")


# ---- bad input: exit 2, one message, no traceback ----------------------------------------------
@pytest.mark.parametrize(
    "argv, expected",
    [
        (["simulate", "--duration", "fast"], ["--duration", "'fast'"]),
        (["sweep", "--temperatures", "-30:90:0"], ["step is 0"]),
        (["sweep", "--temperature", "20", "--temperatures", "0,20"], ["give one of them"]),
        (["sweep", "--resume"], ["--resume needs --out DIR"]),
        (["sweep", "--plot"], ["--plot needs --out DIR"]),
        (["sweep", "--workers", "-1"], ["--workers", "must be >= 0"]),
        (["montecarlo", "--samples", "2", "--spread", "x.toml", "--plot"], ["x.toml"]),
        (["report", "--temperatures", "-45,20", "--out", "r.html"], ["-45", "validity range"]),
        (
            [
                "calibrate",
                "--fit",
                "starter.r_stray_ref",
                "--against",
                "x.csv",
                "--out",
                "f.toml",
                "--temperatures",
                "0:20:0",
            ],
            ["step is 0"],
        ),  # fmt: skip
        (["params", "show", "--set", "engine.bore"], ["section.key=value"]),
        (["compression-test", "--temperature", "-40"], ["-40 C", "validity range"]),
    ],
)
def test_bad_input_exit_2_one_message(capsys, tmp_path, monkeypatch, argv, expected):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, *argv)
    assert_one_error(code, out, err, expected)


def test_a_curve_file_not_utf8_is_one_message(capsys, tmp_path):
    """Issue 23: a non-UTF-8 file given to sweep --min-speed-curve ended in a traceback."""
    curve = tmp_path / "curve.csv"
    curve.write_bytes("temperature_C,min_speed_rpm\n-30,120\n20,90 \xb0C\n".encode("latin-1"))
    code, out, err = run(capsys, "sweep", "--temperature", "20", "--min-speed-curve", str(curve),
                         "--duration", "0.2", "--workers", "0", "--no-progress")  # fmt: skip
    assert_one_error(code, out, err, [str(curve)])

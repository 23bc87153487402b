"""Output safety (issue 12): --out never deletes what cranksim did not write, killed runs
leave nothing the next run does not clean (also the temporaries of cranksim 0.1, issue 23),
concurrent runs into one folder never mix, exit codes say what happened, and single files
(report, parameter set, FMU) are replaced only if cranksim wrote them (issue 23)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from cranksim.cli.main import main
from cranksim.errors import CranksimError, SimulationError
from cranksim.io.atomic import (
    FILE_TAG,
    LEGACY_TEMPORARY_AGE_S,
    MARKER,
    check_output_file,
    check_output_folder,
    file_marker,
    forcing,
    is_cranksim_file,
    locked_folder,
    remove_stale_temporaries,
    write_file_atomically,
    write_folder_atomically,
    write_output_file,
)
from cranksim.params.loader import load_params
from cranksim.studies import cases
from cranksim.studies.runner import RESULTS_FILE, make_case, run_cases

SIM = ["simulate", "--duration", "0.2"]


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


def dead_pid() -> int:
    """The id of a process that has finished (and been reaped)."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


# ---------------------------------------------------------------- the user's files survive
def test_a_folder_cranksim_did_not_write_is_refused_and_kept(in_tmp, capsys):
    important = in_tmp / "important"
    important.mkdir()
    (important / "thesis.docx").write_text("x")
    assert main([*SIM, "--out", "important"]) == 2
    err = capsys.readouterr().err
    assert "cranksim: error: cannot write to important" in err
    assert "thesis.docx" in err and "--force" in err and "Traceback" not in err
    assert listing(important) == ["thesis.docx"]
    assert (important / "thesis.docx").read_text() == "x"
    assert listing(in_tmp) == ["important"]  # no temporary, no lock file left


@pytest.mark.parametrize("out", [".", "$PWD", ".."])
def test_the_working_directory_and_its_parents_are_refused(in_tmp, capsys, out):
    (in_tmp / "notes.txt").write_text("keep")
    target = str(in_tmp) if out == "$PWD" else out
    assert main([*SIM, "--out", target, "--force"]) == 2  # even with --force
    err = capsys.readouterr().err
    assert "working directory" in err and "Traceback" not in err
    assert listing(in_tmp) == ["notes.txt"]


def test_force_replaces_a_foreign_folder(in_tmp, capsys):
    (in_tmp / "old").mkdir()
    (in_tmp / "old" / "stale.csv").write_text("1")
    assert main([*SIM, "--out", "old", "--force"]) == 0
    assert listing(in_tmp / "old") == [MARKER, "summary.json", "trace.csv"]
    marker = json.loads((in_tmp / "old" / MARKER).read_text())
    assert marker["written_by"] == "cranksim"
    assert listing(in_tmp) == ["old"]


def test_a_cranksim_folder_and_an_empty_folder_are_replaced(in_tmp, capsys):
    (in_tmp / "empty").mkdir()
    assert main([*SIM, "--out", "empty"]) == 0
    first = (in_tmp / "empty" / "summary.json").read_text()
    assert main([*SIM, "--out", "empty", "--temperature", "-10"]) == 0  # cranksim's own now
    assert (in_tmp / "empty" / "summary.json").read_text() != first
    assert listing(in_tmp) == ["empty"]


def test_the_api_refuses_too(tmp_path):
    folder = tmp_path / "mine"
    folder.mkdir()
    (folder / "data.txt").write_text("x")
    with pytest.raises(CranksimError, match="was not written by cranksim"):
        write_folder_atomically(folder, lambda tmp: (tmp / "a").write_text("a"))
    assert listing(folder) == ["data.txt"]
    write_folder_atomically(folder, lambda tmp: (tmp / "a").write_text("a"), force=True)
    assert listing(folder) == [MARKER, "a"]


# ---------------------------------------------------------------- killed runs
KILLED_WRITER = textwrap.dedent("""
    import os, signal, sys
    from cranksim.io.atomic import write_folder_atomically
    def fill(tmp):
        (tmp / "trace.csv").write_bytes(b"0" * 100000)
        os.kill(os.getpid(), signal.SIGKILL)  # killed in the middle of writing
    write_folder_atomically(sys.argv[1], fill)
""")


def test_a_killed_run_leaves_only_what_the_next_run_cleans(in_tmp, capsys):
    proc = subprocess.Popen([sys.executable, "-c", KILLED_WRITER, "run"])
    assert proc.wait(timeout=120) == -signal.SIGKILL
    left = listing(in_tmp)
    assert left == [".run.cranksim-lock", f".run.cranksim-tmp-{proc.pid}-" + left[1][-8:]]
    assert main([*SIM, "--out", "run"]) == 0
    assert listing(in_tmp) == ["run"]
    assert listing(in_tmp / "run") == [MARKER, "summary.json", "trace.csv"]


def test_stale_temporaries_of_dead_processes_only_are_removed(tmp_path):
    dead, alive = dead_pid(), os.getpid()
    names = [
        f".run.cranksim-tmp-{dead}-00ff00ff",  # a killed run's folder
        f".run.cranksim-old-{dead}-0badc0de",  # a killed run's replaced folder
        f".run.cranksim-tmp-{alive}-12345678",  # a live process's: kept
        f".run2.cranksim-tmp-{dead}-abcdef01",  # another target: kept
        ".run.abc123",  # not cranksim's naming: kept
    ]
    for name in names[:3]:
        (tmp_path / name).mkdir()
    for name in names[3:]:
        (tmp_path / name).write_text("x")
    removed = remove_stale_temporaries(tmp_path, "run")
    assert sorted(p.name for p in removed) == sorted(names[:2])
    assert listing(tmp_path) == sorted(names[2:])


def test_a_killed_file_writer_is_cleaned_by_the_next_write(tmp_path):
    stale = tmp_path / f".limit.json.cranksim-tmp-{dead_pid()}-deadbeef"
    stale.write_text("partial")
    write_file_atomically(tmp_path / "limit.json", "{}")
    assert listing(tmp_path) == ["limit.json"]


# ---------------------------------------------------------------- one run per folder
LOCK_HOLDER = textwrap.dedent("""
    import sys, time
    from cranksim.io.atomic import locked_folder
    with locked_folder(sys.argv[1]):
        print("locked", flush=True)
        time.sleep(600)
""")


def hold_lock(folder: Path) -> subprocess.Popen:
    proc = subprocess.Popen(
        [sys.executable, "-c", LOCK_HOLDER, str(folder)], stdout=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline().strip() == "locked"
    return proc


def test_a_folder_in_use_is_refused_and_the_lock_dies_with_its_process(in_tmp, capsys):
    holder = hold_lock(in_tmp / "run")
    try:
        assert main([*SIM, "--out", "run"]) == 2
        err = capsys.readouterr().err
        assert f"run is in use by another cranksim run (process {holder.pid})" in err
        assert not (in_tmp / "run").exists()
    finally:
        holder.kill()
        holder.wait()
    assert main([*SIM, "--out", "run"]) == 0  # the killed holder's lock is gone
    assert listing(in_tmp) == ["run"]  # and its lock file removed


def test_the_lock_is_reentrant_in_one_process(tmp_path):
    with locked_folder(tmp_path / "x"), locked_folder(tmp_path / "x"):
        assert (tmp_path / ".x.cranksim-lock").exists()
    assert listing(tmp_path) == []


STUDY = textwrap.dedent("""
    import sys
    from cranksim.params.loader import load_params
    from cranksim.studies.runner import make_case, run_cases
    cases = [make_case(-30 + 5 * k) for k in range(24)]
    run_cases(load_params("ned-r78m45"), cases, out_dir=sys.argv[1], workers=0, duration=4.0)
""")


def test_two_studies_into_one_folder_never_mix(tmp_path, monkeypatch):
    """A second study into the folder of a running one is refused before it computes or
    writes anything (today's failure: every point twice, or two --set values in one file)."""
    out = tmp_path / "sweep"
    first = subprocess.Popen([sys.executable, "-c", STUDY, str(out)])
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not (out / RESULTS_FILE).exists():
            time.sleep(0.01)
        assert (out / RESULTS_FILE).exists(), "the first study did not start"
        calls = []
        monkeypatch.setattr(cases, "simulate", lambda *a, **k: calls.append(a))
        base = load_params("ned-r78m45", ["battery.r_internal_ref=0.006"])
        for resume in (False, True):
            with pytest.raises(CranksimError, match="in use by another cranksim run"):
                run_cases(base, [make_case(20)], out_dir=out, workers=0, resume=resume)
        assert calls == []
    finally:
        first.kill()
        first.wait()
    keys = [json.loads(x)["key"] for x in (out / RESULTS_FILE).read_text().splitlines()]
    assert len(keys) == len(set(keys))
    studies = {json.loads(x)["study"] for x in (out / RESULTS_FILE).read_text().splitlines()}
    assert len(studies) == 1


def test_a_study_into_a_foreign_folder_is_refused_unless_forced(tmp_path):
    folder = tmp_path / "notes"
    folder.mkdir()
    (folder / "todo.txt").write_text("x")
    base = load_params("ned-r78m45")
    with pytest.raises(CranksimError, match="not written by cranksim"):
        run_cases(base, [make_case(20)], out_dir=folder, workers=0, duration=0.5)
    assert listing(folder) == ["todo.txt"]
    run_cases(base, [make_case(20)], out_dir=folder, workers=0, duration=0.5, force=True)
    assert listing(folder) == [MARKER, RESULTS_FILE, "todo.txt"]  # written into, kept


def test_a_study_that_fails_early_leaves_nothing(tmp_path):
    out = tmp_path / "study"
    with pytest.raises(CranksimError, match="tcp://127.0.0.1:1"):
        run_cases(
            load_params("ned-r78m45"), [make_case(20)], scheduler="tcp://127.0.0.1:1", out_dir=out
        )
    assert listing(tmp_path) == []


def test_resume_with_other_settings_is_refused(in_tmp, capsys):
    args = [
        "sweep",
        "--temperature",
        "-10,20",
        "--duration",
        "0.5",
        "--no-progress",
        "--workers",
        "0",
        "--out",
        "sw",
    ]
    assert main(args) == 0
    before = (in_tmp / "sw" / RESULTS_FILE).read_bytes()
    capsys.readouterr()
    assert main([*args, "--resume", "--set", "battery.r_internal_ref=0.006"]) == 2
    assert "different study" in capsys.readouterr().err
    assert (in_tmp / "sw" / RESULTS_FILE).read_bytes() == before


def test_check_output_folder_refuses_a_file_and_a_symlink(tmp_path):
    (tmp_path / "f").write_text("x")
    (tmp_path / "d").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "d")
    with pytest.raises(CranksimError, match="not a folder"):
        check_output_folder(tmp_path / "f")
    with pytest.raises(CranksimError, match="symbolic link"):
        check_output_folder(tmp_path / "link")


# ---------------------------------------------------------------- exit codes of studies
def _failing_at(monkeypatch, bad_temperatures_C):
    real = cases.simulate

    def flaky(params, temperature, **kw):
        if any(abs(temperature - (t + 273.15)) < 1e-9 for t in bad_temperatures_C):
            raise SimulationError("simulation diverged (forced)")
        return real(params, temperature, **kw)

    monkeypatch.setattr(cases, "simulate", flaky)


SWEEP = ["sweep", "--temperature", "-10,20", "--duration", "0.5", "--no-progress", "--workers", "0"]


def test_a_sweep_in_which_every_point_failed_is_an_error(in_tmp, capsys, monkeypatch):
    _failing_at(monkeypatch, [-10, 20])
    assert main([*SWEEP, "--out", "sw"]) == 2
    err = capsys.readouterr().err
    assert "cranksim: error: every one of the 2 points failed" in err
    assert "sw/sweep.csv" in err and "sw/results.jsonl" in err


def test_a_sweep_in_which_some_failed_says_how_many_and_where(in_tmp, capsys, monkeypatch):
    _failing_at(monkeypatch, [-10])
    assert main([*SWEEP, "--out", "sw"]) == 0
    err = capsys.readouterr().err
    assert "cranksim: warning: 1 of 2 points failed" in err and "sw/results.jsonl" in err
    assert main([*SWEEP, "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["failed"] == 1
    assert "1 of 2 points failed; nothing was saved (no --out)" in captured.err


SPREAD = Path(__file__).resolve().parents[2] / "examples" / "spread_ned.toml"


@pytest.mark.parametrize(("bad", "code"), [([-20.0], 2), ([], 0)])
def test_a_monte_carlo_in_which_every_sample_failed_is_an_error(
    in_tmp, capsys, monkeypatch, bad, code
):
    if bad:
        monkeypatch.setattr(
            cases, "simulate", lambda *a, **k: (_ for _ in ()).throw(SimulationError("forced"))
        )
    argv = [
        "montecarlo",
        "--spread",
        str(SPREAD),
        "--samples",
        "3",
        "--sobol",
        "0",
        "--seed",
        "1",
        "--workers",
        "0",
        "--duration",
        "0.5",
        "--temperature",
        "-20",
        "--out",
        "mc",
    ]
    assert main(argv) == code
    err = capsys.readouterr().err
    if bad:
        assert "cranksim: error: every one of the 3 Monte Carlo samples failed" in err
        assert "mc/samples.csv" in err and "mc/results.jsonl" in err
    else:
        assert "samples failed" not in err


# ---------------------------------------------------------------- temporaries of cranksim 0.1
def _age(path: Path, seconds: float) -> None:
    t = time.time() - seconds
    for p in [*path.rglob("*"), path] if path.is_dir() else [path]:
        os.utime(p, (t, t), follow_symlinks=False)


DAY = LEGACY_TEMPORARY_AGE_S


def test_stale_0_1_temporaries_are_removed_after_a_day(tmp_path):
    # cranksim 0.1 (before issue 12): tempfile.mkdtemp(prefix=".run.") for the folder being
    # written, mkdtemp(prefix=".run.old.") holding the replaced one as "x", and
    # mkstemp(prefix=".summary.json.") for a single file: 8 characters of tempfile's alphabet
    folder = tmp_path / ".run.k3j_9x2a"
    folder.mkdir()
    (folder / "trace.csv").write_text("0,1\n")
    old = tmp_path / ".run.old.q0w9e8r7"
    (old / "x").mkdir(parents=True)
    (old / "x" / "summary.json").write_text("{}")
    single = tmp_path / ".run.zz11yy22"
    single.write_text("partial")
    young = tmp_path / ".run.a1b2c3d4"  # an hour old: a 0.1 run may still be writing it
    young.mkdir()
    for p in (folder, old, single):
        _age(p, DAY + 60)
    _age(young, 3600)
    removed = remove_stale_temporaries(tmp_path, "run")
    assert sorted(p.name for p in removed) == sorted(p.name for p in (folder, old, single))
    assert listing(tmp_path) == [young.name]


def test_0_1_lookalikes_that_are_not_cranksims_are_kept(tmp_path):
    keep = {
        ".run.abc123": "file",  # 6 characters: not tempfile's 8
        ".run.ABCDEFGH": "file",  # upper case: not tempfile's alphabet
        ".other.abcdefgh": "file",  # another target
        ".run.nested01": "deep",  # a folder with a sub-sub-folder: not what 0.1 wrote
        ".run.linked01": "link",  # a symbolic link
    }
    for name, kind in keep.items():
        path = tmp_path / name
        if kind == "file":
            path.write_text("mine")
        elif kind == "deep":
            (path / "a" / "b").mkdir(parents=True)
        else:
            path.symlink_to(tmp_path / ".other.abcdefgh")
        _age(path, 10 * DAY)
    assert remove_stale_temporaries(tmp_path, "run") == []
    assert listing(tmp_path) == sorted(keep)


def test_without_a_target_only_a_cranksim_folder_is_cleaned_of_0_1_temporaries(tmp_path):
    stale = tmp_path / ".sweep.csv.abcd_123"
    stale.write_text("partial")
    _age(stale, DAY + 60)
    assert remove_stale_temporaries(tmp_path) == []  # not a cranksim folder: kept
    (tmp_path / MARKER).write_text("{}")
    assert [p.name for p in remove_stale_temporaries(tmp_path)] == [stale.name]


# ---------------------------------------------------------------- single files
def test_a_single_file_replaces_only_what_cranksim_wrote(tmp_path):
    path = tmp_path / "report.html"
    page = f'<html><head><meta name="generator" content="{file_marker("report")}"></head>'
    write_output_file(path, page)
    assert is_cranksim_file(path)
    write_output_file(path, page + "<body>2</body>")  # its own file: replaced
    assert path.read_text().endswith("<body>2</body>")
    mine = tmp_path / "notes.html"
    mine.write_text("<html>my notes</html>")
    with pytest.raises(CranksimError, match="not written by cranksim.*--force"):
        write_output_file(mine, page)
    assert mine.read_text() == "<html>my notes</html>"
    write_output_file(mine, page, force=True)
    assert is_cranksim_file(mine)


def test_the_marker_may_sit_at_the_end_of_a_large_file(tmp_path):
    # an archive's comment (a ZIP's, as in an FMU) is at the end of the file
    data = b"PK" + bytes(200_000) + file_marker("fmu").encode()
    write_output_file(tmp_path / "a.fmu", data)
    assert is_cranksim_file(tmp_path / "a.fmu")
    middle = b"x" * 100_000 + FILE_TAG.encode() + b"y" * 100_000  # nowhere we look
    (tmp_path / "b.fmu").write_bytes(middle)
    assert not is_cranksim_file(tmp_path / "b.fmu")


def test_single_file_refuses_folders_links_and_unmarked_data(tmp_path):
    (tmp_path / "d.html").mkdir()
    with pytest.raises(CranksimError, match="is a folder"):
        check_output_file(tmp_path / "d.html")
    (tmp_path / "l.html").symlink_to(tmp_path / "d.html")
    with pytest.raises(CranksimError, match="symbolic link"):
        check_output_file(tmp_path / "l.html", force=True)
    with pytest.raises(ValueError, match="marker"):
        write_output_file(tmp_path / "new.toml", "a = 1\n")  # a writer must mark its files
    assert not (tmp_path / "new.toml").exists()


def test_single_file_force_follows_the_cli_flag(tmp_path):
    mine = tmp_path / "set.toml"
    mine.write_text("# my own set\n")
    text = f"# {file_marker('parameter set')}\n"
    with forcing(True):
        write_output_file(mine, text)
    assert mine.read_text() == text

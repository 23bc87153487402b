"""cranksim.fmu.export: the FMU file follows the single-file output rule (issue 23: an
existing .fmu was replaced unchecked): replaced when cranksim wrote it, refused otherwise
unless --force, never half-written."""

from __future__ import annotations

import zipfile

import pytest

from cranksim.errors import CranksimError
from cranksim.fmu.export import export_fmu
from cranksim.io.atomic import FILE_TAG, forcing, is_cranksim_file

DEFAULT = "ned-r78m45"


def test_the_fmu_says_cranksim_wrote_it_and_is_replaced_by_the_next_export(tmp_path):
    out = tmp_path / "crank.fmu"
    export_fmu(DEFAULT, out)
    with zipfile.ZipFile(out) as archive:
        assert FILE_TAG in archive.comment.decode()
        assert archive.testzip() is None  # the comment left the archive intact
        names = archive.namelist()
    assert "modelDescription.xml" in names
    assert is_cranksim_file(out)
    first = out.stat().st_mtime_ns
    export_fmu(DEFAULT, out, ["conditions.temperature=253.15"])  # replaced without --force
    assert out.stat().st_mtime_ns >= first and is_cranksim_file(out)


def test_a_file_cranksim_did_not_write_is_kept_unless_forced(tmp_path):
    out = tmp_path / "crank.fmu"
    out.write_bytes(b"the user's own archive")
    with pytest.raises(CranksimError, match=r"not written by cranksim.*--force"):
        export_fmu(DEFAULT, out)
    assert out.read_bytes() == b"the user's own archive"  # untouched
    with forcing(True):
        export_fmu(DEFAULT, out)
    assert is_cranksim_file(out)


@pytest.mark.parametrize(
    ("name", "message"), [("crank.zip", r"must end in \.fmu"), ("dir.fmu", "it is a folder")]
)
def test_bad_output_paths_are_refused_before_the_build(tmp_path, name, message):
    out = tmp_path / name
    if name == "dir.fmu":
        out.mkdir()
    with pytest.raises(CranksimError, match=message):
        export_fmu(DEFAULT, out)

"""The guarded readers of cranksim.io.files: every failure names the file, and where it can,
the line and the field (issue 23: a 5000-digit integer's message named neither)."""

from __future__ import annotations

import sys

import pytest

from cranksim.errors import ParameterError
from cranksim.io.files import MAX_NESTING, load_toml

# Python refuses to convert integers longer than sys.get_int_max_str_digits() (4300 by
# default, CPython 3.11+): the limit the message quotes is the interpreter's own
LIMIT = sys.get_int_max_str_digits() or 4300


def test_a_too_long_integer_names_its_line_and_field(tmp_path):
    path = tmp_path / "big.toml"
    digits = LIMIT + 700
    path.write_text(f'name = "x"\n\n[battery]\n# comment\nr_internal_ref = {"9" * digits}\n')
    with pytest.raises(ParameterError) as info:
        load_toml(path, "parameter file", error=ParameterError)
    text = str(info.value)
    assert str(path) in text
    assert f"line 5, battery.r_internal_ref: a {digits}-digit number" in text
    assert f"at most {LIMIT} digits" in text
    assert "set_int_max_str_digits" not in text  # Python's hint means nothing to a user


def test_a_too_long_integer_in_an_array_of_tables_and_underscores(tmp_path):
    path = tmp_path / "big.toml"
    number = "1_" * (LIMIT + 10) + "1"  # LIMIT + 11 digits
    path.write_text(f"[[cases]]\nlimit = {number}\n")
    with pytest.raises(ParameterError, match=r"line 2, cases\.limit: a \d+-digit number"):
        load_toml(path, "parameter file", error=ParameterError)


def test_malformed_and_too_deep_documents_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[battery\n")
    with pytest.raises(ParameterError, match=r"bad\.toml: malformed TOML"):
        load_toml(bad, "parameter file", error=ParameterError)
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * (MAX_NESTING + 2) + "]" * (MAX_NESTING + 2) + "\n")
    with pytest.raises(ParameterError, match=r"deep\.toml: .*nest"):
        load_toml(deep, "parameter file", error=ParameterError)


def test_the_cli_exits_2_with_the_field(tmp_path, capsys):
    from cranksim.cli.main import main

    path = tmp_path / "big.toml"
    path.write_text("[battery]\nr_internal_ref = " + "9" * (LIMIT + 1) + "\n")
    assert main(["params", "check", str(path)]) == 2
    err = capsys.readouterr().err
    assert "battery.r_internal_ref" in err and "Traceback" not in err

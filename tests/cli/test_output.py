"""The text output helpers of the command line (cranksim.cli.output)."""

from __future__ import annotations

import io

from cranksim.cli import output
from cranksim.params.loader import load_params


def test_source_text():
    assert output.source_text({"source": "thesis 3.8", "defined_in": "a.toml"}) == "thesis 3.8"
    assert output.source_text({"source": "", "defined_in": "a.toml"}) == "(in a.toml)"
    assert output.source_text({"source": None}) == ""


def test_fit_terminal_cuts_only_on_a_terminal(monkeypatch):
    text = "x" * 30 + "\nshort"

    class Tty(io.StringIO):
        def isatty(self):
            return True

    monkeypatch.setattr(output.sys, "stdout", io.StringIO())
    assert output.fit_terminal(text) == text  # a pipe or a file gets every character
    monkeypatch.setattr(output.sys, "stdout", Tty())
    monkeypatch.setattr(output.shutil, "get_terminal_size", lambda: type("S", (), {"columns": 10}))
    assert output.fit_terminal(text) == "x" * 9 + "…\nshort"


def test_parameter_doc_has_unit_status_and_source():
    doc = output.parameter_doc(load_params("ned-r78m45"))
    bore = doc["engine"]["bore"]
    assert bore["value"] == 0.081 and bore["unit"] == "m" and bore["status"] == "given"
    assert "81 mm" in bore["source"] and "defined_in" not in bore  # not a derived set

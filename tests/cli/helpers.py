"""Running the command line in-process (``cranksim.cli.main.main``) in the CLI tests."""

from __future__ import annotations

import json
import re

from cranksim.cli.main import main


def run(capsys, *argv: str) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``cranksim ARGV``."""
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def run_json(capsys, *argv: str) -> dict:
    """The one JSON object ``cranksim ARGV --json`` prints (the whole of stdout)."""
    code, out, err = run(capsys, *argv, "--json")
    assert code == 0, err
    return json.loads(out)


ERROR_LINE = re.compile(r"^cranksim( [a-z-]+)*: error: ")  # argparse's names the command


def assert_one_error(code: int, out: str, err: str, expected: list[str], *, first: bool = False):
    """Exit code 2, nothing on stdout, exactly one error line on stderr (``cranksim:
    error:``, or argparse's ``cranksim COMMAND: error:``; with ``first`` it is the very
    first line: no warning or usage before it), no traceback, and every ``expected``
    fragment in the message (that line and its continuation lines)."""
    assert code == 2, (code, err)
    assert out == ""
    if first:
        assert err.startswith("cranksim: error: "), err
    lines = err.splitlines()
    at = [k for k, ln in enumerate(lines) if ERROR_LINE.match(ln)]
    assert len(at) == 1 and err.count("error:") == 1, err
    assert "Traceback" not in err
    message = "\n".join(lines[at[0] :])
    for text in expected:
        assert text in message, (text, err)

"""The old spellings of the command line, accepted for one more version with a warning.

The one vocabulary (``--temperature T`` one value everywhere, ``--temperatures SPEC`` where a
command takes several, ``--plot`` a flag whose figures go into ``--out DIR``) renamed a few
options. :func:`rewrite` turns an old spelling into the new one before the arguments are
parsed, so the parsers (and their ``--help``) know only the new spelling, and says so on
stderr: ``cranksim: warning: --x is deprecated, use --y``. :data:`DEPRECATED` lists them
(the documentation's CLI reference prints the table).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from cranksim.cli.common import NEGATIVE_VALUE

#: what the rewritten arguments add to the parsed namespace (name -> value)
Extra = dict[str, Any]
Rewriter = Callable[[list[str], Extra, list[str]], list[str]]


@dataclass(frozen=True)
class Spelling:
    """An old spelling of ``command``, its replacement and the function that rewrites it."""

    command: str
    old: str
    new: str
    rewrite: Rewriter


def _is_value(token: str) -> bool:
    return not token.startswith("-") or bool(NEGATIVE_VALUE.match(token))


def _is_spec(text: str) -> bool:
    return ":" in text or "," in text


def _occurrences(args: list[str], option: str) -> list[tuple[int, int, list[str]]]:
    """(start, end, values) of every ``option V...`` / ``option=V`` in ``args``."""
    out = []
    i = 0
    while i < len(args):
        tok = args[i]
        if tok == "--":
            break
        if tok.startswith(option + "="):
            out.append((i, i + 1, [tok.split("=", 1)[1]]))
        elif tok == option:
            j = i + 1
            while j < len(args) and _is_value(args[j]):
                j += 1
            out.append((i, j, args[i + 1 : j]))
            i = j
            continue
        i += 1
    return out


def _sweep_temperature(args: list[str], extra: Extra, notes: list[str]) -> list[str]:
    """sweep: ``--temperature START:STOP:STEP`` (or a list) -> ``--temperatures``."""
    for start, end, values in reversed(_occurrences(args, "--temperature")):
        if len(values) == 1 and _is_spec(values[0]):
            notes.append(
                f"--temperature {values[0]} is deprecated, use --temperatures {values[0]} "
                "(--temperature is one temperature in every command)"
            )
            args = [*args[:start], "--temperatures", values[0], *args[end:]]
    return args


def _report_temperature(args: list[str], extra: Extra, notes: list[str]) -> list[str]:
    """report: ``--temperature T1 T2 ...`` (several, repeated or a SPEC) -> ``--temperatures``."""
    found = _occurrences(args, "--temperature")
    values = [v for _, _, vs in found for v in vs]
    if len(values) <= 1 and not any(_is_spec(v) for v in values):
        return args
    spec = ",".join(values) if len(values) > 1 else values[0]
    notes.append(
        f"--temperature {' '.join(values)} is deprecated, use --temperatures {spec} "
        "(--temperature is one temperature in every command)"
    )
    for start, end, _ in reversed(found):
        args = [*args[:start], *args[end:]]
    return [*args, "--temperatures", spec]


def _characteristic_plot(args: list[str], extra: Extra, notes: list[str]) -> list[str]:
    """characteristic: ``--plot FILE.png`` -> ``--plot`` (the figure still goes to FILE)."""
    for start, end, values in reversed(_occurrences(args, "--plot")):
        if values:
            extra["plot_file"] = values[0]
            notes.append(
                f"--plot {values[0]} is deprecated, use --plot --out DIR (the figure is "
                "DIR/characteristic.png)"
            )
            # what followed the file is not --plot's: left for the parser to judge
            args = [*args[:start], "--plot", *values[1:], *args[end:]]
    return args


def _montecarlo_no_plots(args: list[str], extra: Extra, notes: list[str]) -> list[str]:
    """montecarlo: ``--no-plots`` -> nothing (figures are drawn only with ``--plot``)."""
    if "--no-plots" in args:
        notes.append("--no-plots is deprecated, leave it out (figures are drawn only with --plot)")
        args = [a for a in args if a != "--no-plots"]
    return args


DEPRECATED: tuple[Spelling, ...] = (
    Spelling(
        "sweep",
        "--temperature START:STOP:STEP",
        "--temperatures START:STOP:STEP",
        _sweep_temperature,
    ),
    Spelling("report", "--temperature T1 T2 ...", "--temperatures T1,T2,...", _report_temperature),
    Spelling("characteristic", "--plot FILE.png", "--plot --out DIR", _characteristic_plot),
    Spelling("montecarlo", "--no-plots", "(no --plot)", _montecarlo_no_plots),
)


def _command_index(argv: list[str]) -> int | None:
    for i, tok in enumerate(argv):
        if tok == "--":
            return None
        if not tok.startswith("-"):
            return i
    return None


def rewrite(argv: list[str]) -> tuple[list[str], Extra, list[str]]:
    """``argv`` with every old spelling of its command in the new one, the values to add to
    the parsed namespace, and the deprecation messages (without the ``cranksim: warning:``
    prefix)."""
    argv = list(argv)
    k = _command_index(argv)
    if k is None:
        return argv, {}, []
    command, rest = argv[k], argv[k + 1 :]
    extra: Extra = {}
    notes: list[str] = []
    for spelling in DEPRECATED:
        if spelling.command == command:
            rest = spelling.rewrite(rest, extra, notes)
    return [*argv[: k + 1], *rest], extra, notes

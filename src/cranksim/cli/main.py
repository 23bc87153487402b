"""The ``cranksim`` command line: one module per command, thin.

Every command is a module of :mod:`cranksim.cli` with ``add(subparsers)`` (its arguments)
and ``run(args) -> int`` (calls the public library function and prints). :data:`COMMANDS`
registers them, one line each, in the order and the group of ``cranksim --help``. Commands
that produce numbers accept ``--json`` and then print exactly one JSON object on stdout.
Temperatures are given in degC and angles in degrees on the command line; the API gets SI.
A command module imports the library inside ``run``, so that the parser (and ``--help``)
loads no NumPy and a command loads only what it uses.

Exit codes: 0 success, 1 a validation case failed (or a calibration did not converge), 2 a
usage or user error (one message on stderr, prefixed ``cranksim: error:``), 130 interrupted.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings

from cranksim.cli.common import EXIT_INTERRUPTED, FORCE_DEST, PROG, allow_negative_values, warn
from cranksim.errors import CranksimError, CranksimWarning

#: the groups of ``cranksim --help``, in order
GROUPS = {
    "run": "run the model",
    "studies": "studies (many runs)",
    "parameters": "parameter sets",
    "outputs": "outputs and interfaces",
}
#: (module of cranksim.cli, group): one line registers a command
COMMANDS: tuple[tuple[str, str], ...] = (
    ("simulate", "run"),
    ("start", "run"),
    ("characteristic", "run"),
    ("compression", "run"),
    ("sweep", "studies"),
    ("limit", "studies"),
    ("size", "studies"),
    ("attempts", "studies"),
    ("friction", "studies"),
    ("montecarlo", "studies"),
    ("compare", "studies"),
    ("calibrate", "studies"),
    ("validate", "studies"),
    ("params", "parameters"),
    ("report", "outputs"),
    ("fmu", "outputs"),
)


def _register(sub: argparse._SubParsersAction, module_name: str) -> list[tuple[str, str]]:
    """Add one command module's parser(s); returns (name, help) of each command it added."""
    module = importlib.import_module(f"cranksim.cli.{module_name}")
    before = set(sub.choices)
    module.add(sub)
    helps = {a.dest: a.help or "" for a in sub._choices_actions}
    added = [name for name in sub.choices if name not in before]
    for name in added:
        parser = sub.choices[name]
        if parser.get_default("func") is None:
            parser.set_defaults(func=module.run)
    return [(name, helps.get(name, "")) for name in added]


def command_groups(parser: argparse.ArgumentParser) -> dict[str, list[tuple[str, str]]]:
    """The commands of ``parser`` (from :func:`build_parser`) by group: (name, help)."""
    return parser._cranksim_groups  # type: ignore[attr-defined]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``cranksim`` command."""
    from cranksim import __version__

    parser = argparse.ArgumentParser(
        prog=PROG,
        usage="%(prog)s [-h] [--version] COMMAND ...",
        description="Simulator of engine cranking systems (battery, cable, PMDC starter, "
        "crank-angle resolved diesel engine losses).",
        epilog=f"Temperatures are in degC, angles in degrees; parameter values are SI. "
        f"'{PROG} COMMAND --help' describes a command.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True, prog=PROG)
    sub.help = argparse.SUPPRESS  # listed by group below instead
    groups: dict[str, list[tuple[str, str]]] = {g: [] for g in GROUPS}
    for module_name, group in COMMANDS:
        groups.setdefault(group, []).extend(_register(sub, module_name))
    for group, commands in groups.items():
        section = parser.add_argument_group(f"{GROUPS.get(group, group)}")
        for name, help_ in commands:  # shown, not parsed: not in parser._actions
            section._group_actions.append(
                argparse.Action(option_strings=[], dest=name, metavar=name, help=help_)
            )
    optionals = parser._optionals  # after the commands in --help
    parser._action_groups.remove(optionals)
    parser._action_groups.append(optionals)
    parser._cranksim_groups = groups  # type: ignore[attr-defined]
    allow_negative_values(parser)  # -1e1, -1e-3, -30:90:10 are values in every command
    return parser


def _warning_printer(texts: set[str], more: list[str]):
    """A ``warnings.showwarning`` that prints cranksim's own warnings (extrapolation) on
    stderr as ``cranksim: warning: ...``: the first of each kind (its text before ``"; at "``)
    in full, other new texts of that kind only collected in ``more``; other warnings as
    Python does."""
    default = warnings.showwarning

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        if not issubclass(category, CranksimWarning):
            default(message, category, filename, lineno, file, line)
            return
        text = str(message)
        if text in texts:
            return
        kinds = {t.split("; at ")[0] for t in texts}
        texts.add(text)
        if text.split("; at ")[0] in kinds:
            more.append(text)
        else:
            warn(text)

    return show


def _run(args: argparse.Namespace) -> int:
    """``args.func(args)`` with cranksim's warnings printed by :func:`_warning_printer`."""
    texts: set[str] = set()
    more: list[str] = []
    with warnings.catch_warnings():
        warnings.simplefilter("always", CranksimWarning)
        warnings.showwarning = _warning_printer(texts, more)
        try:
            return int(args.func(args))
        finally:
            if more:
                warn(f"... and at {len(more)} more temperature(s) outside the fitted range")


def _parse(argv: list[str]) -> argparse.Namespace | int:
    """The parsed arguments (old spellings rewritten, with their warnings), or the exit
    code of a usage error (2) or of ``--help``/``--version`` (0)."""
    from cranksim.cli.deprecated import rewrite

    argv, extra, notes = rewrite(argv)
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    for note in notes:
        warn(note)
    for name, value in extra.items():
        setattr(args, name, value)
    return args


def main(argv: list[str] | None = None) -> int:
    """Run the ``cranksim`` command; returns the exit code."""
    args = _parse(sys.argv[1:] if argv is None else list(argv))
    if isinstance(args, int):
        return args
    try:
        from cranksim.io.atomic import forcing

        with forcing(getattr(args, FORCE_DEST, False)):  # --force of the --out DIR commands
            return _run(args)
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `cranksim params show | head`
        try:
            sys.stdout = open(os.devnull, "w")  # silence the flush at exit
        except OSError:
            pass
        return 141
    except (CranksimError, OSError) as exc:
        message = str(exc)
        if isinstance(exc, OSError) and not isinstance(exc, CranksimError):
            where = f": {exc.filename}" if getattr(exc, "filename", None) else ""
            message = f"{exc.strerror or exc}{where}"
        from cranksim.cli.common import error

        error(message)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

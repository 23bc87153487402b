"""Pieces shared by the ``cranksim`` command modules.

Argument types, the options of the one vocabulary (``--params``, ``--set``, ``--json``,
``--out``, ``--temperature``, ``--temperatures``, ``--plot``, ``--no-progress``,
``--workers``/``--scheduler``, ...), loading the parameter set the options name (with the
rule for an option and a ``--set`` of the same parameter), the checks of option values and
the output helpers (JSON on stdout, text tables, warnings on stderr).

Leaf module: it imports nothing of the command modules and, at the top, nothing but the
standard library and :mod:`cranksim.errors` (``cranksim --help`` and the parser of every
command load without NumPy).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from cranksim.errors import CranksimError

PROG = "cranksim"
DEFAULT_PARAMS = "ned-r78m45"
BENCH_PARAMS = "r78m45-bench"
IMPROVED_PARAMS = "ned-r78m45-improved"
EXIT_INTERRUPTED = 130
AIDS = ("none", "glow_plugs", "intake_heater")  # start.aid

# help texts of the shared options ("{default}" is the option's default)
PARAMS_HELP = "built-in parameter set or TOML file (default {default})"
PARAMS_HELP_COLON = "built-in parameter set or TOML file (default: {default})"
SET_HELP = "override one parameter (repeatable)"
SET_HELP_SI = "override one parameter (SI value, TOML syntax); repeatable"
JSON_HELP = "print one JSON object on stdout and nothing else"
DURATION_HELP = "simulated time per run [s] (default the set's simulation.duration)"
TEMPERATURES_HELP = (
    "ambient temperatures [degC]: START:STOP:STEP (end included), a comma list or one value"
)
WORKERS_HELP = "worker processes of the local Dask cluster (default: one per core; 0: in-process)"
SCHEDULER_HELP = "run on an existing Dask cluster (its scheduler's address, tcp://host:port)"

# "-30:90:10", "-30,0,20", "-1e1" and "-1e-3" are values, not options (argparse's own
# matcher only knows plain negative numbers such as -10 and -0.5); set on every parser
NEGATIVE_VALUE = re.compile(r"^-\.?\d")

_T = TypeVar("_T")


# ---------------------------------------------------------------- argument types
def _convert(text: str, convert: Callable[[str], _T], what: str) -> _T:
    try:
        return convert(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not {what}: {text!r}") from None


def finite(text: str) -> float:
    """Argument type: a finite float."""
    value = _convert(text, float, "a number")
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def positive_int(text: str) -> int:
    """Argument type: an integer >= 1."""
    value = _convert(text, int, "an integer")
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1: {text!r}")
    return value


def non_negative_int(text: str) -> int:
    """Argument type: an integer >= 0."""
    value = _convert(text, int, "an integer")
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0: {text!r}")
    return value


def align_current(text: str) -> float | None:
    """Argument type of ``--align-current``: a positive current [A], or none/off (None)."""
    if text.strip().lower() in ("none", "off"):
        return None
    value = _convert(text, float, "a current [A] nor 'none'")
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive current [A]: {text!r}")
    return value


def temperature_spec(text: str) -> list[float]:
    """Argument type: temperatures [degC], ``START:STOP:STEP``, a comma list or one value."""
    from cranksim.studies.sweep import parse_range

    try:
        return parse_range(text, "temperatures")
    except CranksimError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


# ---------------------------------------------------------------- shared options
def add_params_arguments(
    p: Any,
    default: str = DEFAULT_PARAMS,
    *,
    params_help: str = PARAMS_HELP,
    set_help: str = SET_HELP_SI,
    dest: str = "set",
) -> None:
    """``--params NAME_OR_FILE`` and the repeatable ``--set SECTION.KEY=VALUE`` (into ``dest``).

    ``p`` is a parser or an argument group; ``params_help`` may name ``{default}``.
    """
    p.add_argument(
        "--params",
        metavar="NAME_OR_FILE",
        default=default,
        help=params_help.format(default=default),
    )
    p.add_argument(
        "--set",
        metavar="SECTION.KEY=VALUE",
        action="append",
        default=[],
        dest=dest,
        help=set_help,
    )


def add_json_argument(p: Any, help: str = JSON_HELP) -> None:
    """``--json``: print one JSON object on stdout."""
    p.add_argument("--json", action="store_true", help=help)


FORCE_DEST = "force_out"  # the Namespace attribute of --force (see add_out_argument)
FORCE_HELP = (
    "let --out replace (or write into) an existing folder that cranksim did not write; "
    "without it such a folder is refused"
)


def add_out_argument(
    p: Any, metavar: str, help: str, *, required: bool = False, folder: bool | None = None
) -> None:
    """``--out``: where the command writes (default None); for a folder (``folder``, by
    default when ``metavar`` is ``DIR``) also ``--force``.

    An output folder is only replaced or written into if cranksim wrote it (its marker) or
    it is empty; ``--force`` lifts that (see :mod:`cranksim.io.atomic`, whose writers take
    the flag through :func:`cranksim.io.atomic.forcing`, set by the main CLI).
    """
    p.add_argument("--out", metavar=metavar, default=None, required=required, help=help)
    wanted = folder if folder is not None else metavar == "DIR"
    # a command whose own --force means something else keeps it (compare: a measurement's
    # temperature outside the model's range); its --out then never replaces a foreign folder
    if wanted and "--force" not in getattr(p, "_option_string_actions", {}):
        p.add_argument("--force", action="store_true", dest=FORCE_DEST, help=FORCE_HELP)


def add_format_argument(p: Any, what: str) -> None:
    """``--format csv|parquet``: the format of the table(s) ``what`` written into --out
    (default csv; :mod:`cranksim.io.tables`)."""
    p.add_argument(
        "--format",
        choices=("csv", "parquet"),
        default="csv",
        dest="table_format",
        help=f"format of {what} in --out: csv (default) or parquet (zstd-compressed; a trace "
        "at the CSV's 8 significant digits, study tables exact; the columns' units and "
        "descriptions in its metadata)",
    )


def add_temperature_argument(p: Any, help: str, *, type: Any = finite, **kwargs: Any) -> None:
    """``--temperature C`` [degC]: one finite number, default None."""
    kwargs.setdefault("metavar", "C")
    kwargs.setdefault("default", None)
    p.add_argument("--temperature", type=type, help=help, **kwargs)


def add_temperatures_argument(p: Any, help: str = TEMPERATURES_HELP, default: Any = None) -> None:
    """``--temperatures SPEC`` [degC]: START:STOP:STEP, a comma list or one value."""
    p.add_argument("--temperatures", default=default, metavar="SPEC", help=help)


def add_duration_argument(p: Any, help: str = DURATION_HELP, type: Any = finite) -> None:
    """``--duration S`` [s], default None."""
    p.add_argument("--duration", type=type, default=None, metavar="S", help=help)


def add_align_current_argument(p: Any, help: str) -> None:
    """``--align-current A`` (default 50 A; 'none' keeps the recorded time)."""
    p.add_argument("--align-current", type=align_current, default=50.0, metavar="A", help=help)


def add_cluster_arguments(
    p: Any, workers_help: str = WORKERS_HELP, scheduler_help: str = SCHEDULER_HELP
) -> None:
    """``--workers N`` and ``--scheduler ADDRESS`` of the studies that run on Dask."""
    p.add_argument("--workers", type=non_negative_int, default=None, metavar="N", help=workers_help)
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", help=scheduler_help)


def add_progress_argument(p: Any) -> None:
    """``--no-progress``: no progress bar on stderr."""
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")


def add_plot_argument(p: Any, what: str = "the figures (PNG)") -> None:
    """``--plot``: a flag; the figures go into ``--out DIR`` (see :func:`check_plot`)."""
    p.add_argument("--plot", action="store_true", help=f"also write {what} into --out DIR")


def add_resume_argument(p: Any, what: str = "study") -> None:
    """``--resume``: continue an interrupted study in ``--out`` from its results.jsonl."""
    p.add_argument(
        "--resume",
        action="store_true",
        help=f"continue an interrupted {what} in --out: finished runs are reused",
    )


def allow_negative_values(p: argparse.ArgumentParser) -> None:
    """Let values such as ``-30:90:10`` or ``-1e-3`` follow an option (see
    :data:`NEGATIVE_VALUE`), in ``p`` and every sub-command parser below it."""
    p._negative_number_matcher = NEGATIVE_VALUE
    for action in p._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in set(action.choices.values()):
                allow_negative_values(sub)


# ---------------------------------------------------------------- parameters and conflicts
#: an option that sets its parameter per case (a sweep's temperature axis): it always wins
PER_CASE = object()


class Option(tuple):
    """An option that sets a parameter: ``Option(text, value, apply=False)``.

    ``text`` is the option as the user knows it (``"--temperature"``), ``value`` its SI value
    (None: not given; :data:`PER_CASE`: set per case by the study), ``apply``: write the
    value into the loaded set (else the library gets it as an argument, which wins).
    """

    def __new__(cls, text: str, value: Any, apply: bool = False):
        return super().__new__(cls, (text, value, apply))


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, int | float) and isinstance(b, int | float):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
    return a == b


def option_conflicts(sets: Sequence[str], options: Mapping[str, tuple]) -> list[str]:
    """The rule for an option and a ``--set`` of the same parameter: **the option wins**.

    ``options`` maps a parameter path to an :class:`Option` (or a plain ``(text, value)``).
    Warns, naming both, for every ``--set`` whose value differs from the option's (the same
    value is no conflict); returns the ``--set`` texts that an applied option replaces (left
    out of the overrides, so that the option's value is the only one).
    """
    from cranksim.params.loader import parse_override

    replaced = []
    for text in sets:
        path, value = parse_override(text)
        if path not in options:
            continue
        option, own, apply = Option(*options[path])
        if own is PER_CASE or not _same(own, value):
            warn(f"{option} and --set {text} both set {path}; {option} wins")
        if apply and own is not PER_CASE:
            replaced.append(text)
    return replaced


def warn_conflicts(sets: Sequence[str], options: dict[str, str]) -> None:
    """Warn when an option and a ``--set`` name the same parameter: the option wins.

    ``options`` maps a parameter path to the option given for it (``"--stiff-source"``).
    """
    option_conflicts(sets, {path: Option(option, PER_CASE) for path, option in options.items()})


def _sets_of(args: argparse.Namespace, dest: str | None) -> list[str]:
    if dest is None:
        dest = "set" if hasattr(args, "set") else "overrides"
    return list(getattr(args, dest, None) or [])


def load_from_args(
    args: argparse.Namespace,
    extra: Sequence[str] | Mapping[str, Any] = (),
    *,
    dest: str | None = None,
    options: Mapping[str, tuple] | None = None,
):
    """The parameter set of ``--params`` with the ``--set`` overrides (in ``dest``; default
    ``args.set``), then ``extra`` overrides (``section.key=value`` texts or a mapping).

    ``options``: the command's options that set a parameter (path -> :class:`Option`; see
    :func:`option_conflicts`): the option wins over a ``--set`` of the same parameter, with
    a warning naming both; a parameter set twice by ``--set`` takes the last value, with a
    warning (the loader's). An applied option's value comes after the ``--set`` overrides.
    """
    from cranksim.params.loader import load_params

    sets = _sets_of(args, dest)
    given = {p: Option(*o) for p, o in (options or {}).items() if o[1] is not None}
    replaced = option_conflicts(sets, given) if given else []
    sets = [s for s in sets if s not in replaced]
    own = {p: o[1] for p, o in given.items() if o[2] and o[1] is not PER_CASE}
    pairs = list(extra.items()) if isinstance(extra, Mapping) else []
    more = [] if isinstance(extra, Mapping) else list(extra)
    more += [f"{p}={_toml_literal(v)}" for p, v in [*pairs, *own.items()]]
    loaded = load_params(args.params, [*sets, *more])
    for message in loaded.warnings:
        warn(message)
    return loaded


def _toml_literal(value: Any) -> str:
    """``value`` in TOML syntax (the value of a ``--set`` text)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_literal(v) for v in value) + "]"
    return repr(float(value)) if isinstance(value, float) else repr(value)


def celsius_to_kelvin(value: float | None) -> float | None:
    """degC -> K, rounded so that -30 C is 243.15 K (not 243.14999999999998); None stays."""
    return None if value is None else round(float(value) + 273.15, 10)


def temperature_K(value_C: float | None, label: str = "temperature") -> float | None:
    """``--temperature`` [degC] as kelvin, checked against the validity range (None stays)."""
    if value_C is None:
        return None
    from cranksim.units import check_temperature

    return check_temperature(celsius_to_kelvin(value_C), label)


def temperatures_of(
    args: argparse.Namespace, default: str | None, option: str = "--temperatures"
) -> list[float] | None:
    """The temperatures [degC] of ``--temperature T`` (one) or ``--temperatures SPEC``."""
    from cranksim.studies.sweep import parse_range

    one, spec = getattr(args, "temperature", None), getattr(args, "temperatures", None)
    if one is not None and spec is not None:
        raise CranksimError(
            "--temperature T is one temperature, --temperatures SPEC several: give one of them"
        )
    if one is not None:
        return [float(one)]
    spec = default if spec is None else spec
    return None if spec is None else parse_range(spec, option)


# ---------------------------------------------------------------- checks
def check_study_temperature(value: float | None, option: str) -> None:
    """CranksimError unless the study temperature [degC] is inside the model's range."""
    from cranksim.units import T_MAX_K, T_MIN_K, ZERO_CELSIUS_K

    lo, hi = T_MIN_K - ZERO_CELSIUS_K, T_MAX_K - ZERO_CELSIUS_K
    if value is not None and not (math.isfinite(value) and lo - 1e-9 <= value <= hi + 1e-9):
        raise CranksimError(
            f"{option} {value:g}: outside the model's validity range {lo:+g} .. {hi:+g} degC"
        )


def check_duration(value: float | None) -> None:
    """CranksimError unless ``--duration`` is None or 0 < value <= 120 s."""
    if value is not None and not (math.isfinite(value) and 0 < value <= 120):
        raise CranksimError(f"--duration {value:g}: allowed 0 < duration <= 120 s")


def check_min_speed(value: float) -> float:
    """``value`` if ``--min-speed`` is a positive finite speed [rpm], else CranksimError."""
    if not (math.isfinite(value) and value > 0):
        raise CranksimError(f"--min-speed {value:g}: must be a positive speed [rpm]")
    return value


def check_plot(args: argparse.Namespace) -> None:
    """``--plot`` needs ``--out DIR`` (the figures are written into that folder)."""
    if getattr(args, "plot", False) and getattr(args, "out", None) is None:
        raise CranksimError("--plot needs --out DIR: the figures are written into that folder")


def check_resume(args: argparse.Namespace) -> None:
    """``--resume`` needs ``--out DIR`` (the folder of the interrupted study)."""
    if getattr(args, "resume", False) and getattr(args, "out", None) is None:
        raise CranksimError("--resume needs --out DIR (the folder of the interrupted study)")


def runner_options(args: argparse.Namespace) -> dict[str, Any]:
    """The study runner's keyword arguments from ``--out``, ``--resume``, ``--workers``,
    ``--scheduler`` and ``--no-progress`` (:func:`cranksim.studies.runner.run_cases`)."""
    check_resume(args)
    out: dict[str, Any] = {"progress": not getattr(args, "no_progress", False)}
    for name in ("workers", "scheduler"):
        if getattr(args, name, None) is not None:
            out[name] = getattr(args, name)
    if getattr(args, "out", None) is not None:
        out["out_dir"] = args.out
        out["resume"] = bool(getattr(args, "resume", False))
    return out


def check_parent_folder(path: Path) -> Path:
    """The nearest existing ancestor of ``path``; CranksimError if it is not a folder."""
    probe = path.resolve().parent
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise CranksimError(f"cannot write to {path}: {probe} is not a folder")
    return probe


def check_writable(path: Path) -> None:
    """Fail before a long run if output folder ``path`` cannot be created or must not be
    replaced (not written by cranksim and no ``--force``; the working directory; ...).
    Creates nothing itself."""
    from cranksim.io.atomic import check_output_folder

    path = Path(path)
    probe = check_parent_folder(path)
    if not os.access(probe, os.W_OK | os.X_OK):
        raise CranksimError(f"cannot write to {path}: {probe} is not writable")
    if path.exists() and not path.is_dir():
        raise CranksimError(f"cannot write to {path}: it exists and is not a folder")
    check_output_folder(path)


def report_failures(what: str, failed: int, total: int, where: str | None) -> int:
    """The exit code of a study of ``total`` runs of which ``failed`` failed (0 or 2), with
    a message on stderr: how many failed and where they are recorded (``where``, or not
    saved). Every run failed: an error (exit 2); some: a warning (exit 0)."""
    saved = f"the errors are recorded in {where}" if where else "nothing was saved (no --out)"
    if total > 0 and failed == total:
        error(f"every one of the {total} {what} failed; {saved}")
        return 2
    if failed:
        warn(f"{failed} of {total} {what} failed; {saved}")
    return 0


# ---------------------------------------------------------------- output
def jsonable(obj: Any) -> Any:
    """JSON-safe copy: numpy scalars/arrays to Python, non-finite floats to None."""
    if isinstance(obj, dict):
        return {str(k): jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, str):  # numpy scalar or array
        return jsonable(obj.tolist())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def print_json(doc: dict[str, Any], *, indent: int | None = None, clean: bool = True) -> None:
    """Print ``doc`` as one JSON object (through :func:`jsonable` unless ``clean=False``:
    the caller's document is JSON-ready and a non-finite float is an error)."""
    print(json.dumps(jsonable(doc) if clean else doc, indent=indent, allow_nan=False))


def num(value: Any, spec: str = ".4g") -> str:
    """``value`` formatted with ``spec``; '-' for None and non-finite floats."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return format(value, spec)


def fmt(value: Any, exact: bool = False) -> str:
    """A value for a text table: 5 significant digits, or ``exact`` (shortest round trip)."""
    if isinstance(value, bool) or value is None:
        return str(value).lower() if isinstance(value, bool) else "-"
    if isinstance(value, float):
        return repr(value) if exact else f"{value:.5g}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(fmt(v, exact) for v in value) + "]"
    return str(value)


def table(
    headers: Sequence[str], rows: Sequence[Sequence[str]], right: bool = True, rule: bool = True
) -> str:
    """A text table: columns two spaces apart, right (or left) aligned, a rule of dashes
    under the headers (unless ``rule=False``), trailing blanks stripped."""
    widths = [max([len(h), *(len(r[k]) for r in rows)]) for k, h in enumerate(headers)]
    just = str.rjust if right else str.ljust
    lines = ["  ".join(just(h, w) for h, w in zip(headers, widths, strict=True))]
    if rule:
        lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(just(c, w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(line.rstrip() for line in lines)


def error(message: str) -> None:
    """``cranksim: error: message`` on stderr."""
    print(f"{PROG}: error: {message}", file=sys.stderr)


def warn(message: str) -> None:
    """``cranksim: warning: message`` on stderr."""
    print(f"{PROG}: warning: {message}", file=sys.stderr)

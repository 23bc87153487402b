"""The ``attempts`` sub-command: repeated start attempts with the starter and battery heating
and recovering in the pauses (:func:`cranksim.studies.attempts.attempts`), or with ``--duty N``
a stop-start duty of N warm restarts an hour (:func:`cranksim.studies.duty.duty`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from cranksim.cli.common import (
    add_format_argument,
    add_json_argument,
    add_out_argument,
    add_params_arguments,
    add_temperature_argument,
    check_writable,
    finite,
    load_from_args,
    num,
    positive_int,
    print_json,
    table,
    warn,
)
from cranksim.errors import CranksimError

AIDS = ("none", "glow_plugs", "intake_heater")


def add(subparsers) -> None:
    """Add ``attempts`` to an argparse ``subparsers`` object."""
    p = subparsers.add_parser(
        "attempts",
        help="repeated start attempts: starter and battery heating, recovery, protection",
        description="Attempts of --crank seconds with --pause seconds between them, carrying "
        "the starter's temperatures (lumped thermal network) and the battery's charge, "
        "temperature and polarisation from one to the next; per attempt whether it started, "
        "speed, current, voltage, state of charge and the hottest winding against its "
        "insulation class. With --duty N: N warm restarts an hour with driving between.",
    )
    add_params_arguments(p.add_argument_group("parameters"), default="ned-r78m45")
    add_temperature_argument(p, "ambient temperature [degC] (default: the set's)")
    p.add_argument(
        "--crank",
        type=finite,
        default=None,
        metavar="S",
        help="cranking time of an attempt [s] (default 10; a duty's restart 1)",
    )
    p.add_argument(
        "--pause",
        type=finite,
        default=30.0,
        metavar="S",
        help="pause after each attempt [s] (default 30)",
    )
    p.add_argument(
        "--count", type=positive_int, default=5, metavar="N", help="attempts at most (default 5)"
    )
    p.add_argument("--aid", choices=AIDS, default=None, help="start aid of the whole starts")
    p.add_argument(
        "--no-start",
        action="store_true",
        help="cranking runs without combustion instead of whole starts",
    )
    p.add_argument(
        "--duty",
        type=finite,
        default=None,
        metavar="N",
        help="stop-start duty: N warm restarts an hour instead of the attempts",
    )
    p.add_argument(
        "--hours", type=finite, default=1.0, metavar="H", help="length of the duty [h] (default 1)"
    )
    p.add_argument(
        "--recharge-current",
        type=finite,
        default=None,
        metavar="A",
        help="alternator current into the battery while driving [A] (duty)",
    )
    p.add_argument(
        "--engine-temperature",
        type=finite,
        default=None,
        metavar="C",
        help="engine block at the starter flange [degC] (default: the ambient; "
        "a duty's warm engine 90)",
    )
    add_json_argument(p)
    add_out_argument(p, "DIR", "write the history (trace.csv) and summary.json into DIR")
    add_format_argument(p, "the history")
    p.add_argument(
        "--plot", action="store_true", help="also write attempts.png (duty.png) into --out DIR"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from cranksim.io.result_folder import write_result
    from cranksim.studies.attempts import attempts
    from cranksim.studies.duty import duty
    from cranksim.units import celsius_to_kelvin

    if args.plot and args.out is None:
        raise CranksimError("--plot needs --out DIR: the figures are written into that folder")
    loaded = load_from_args(args)
    t = None if args.temperature is None else celsius_to_kelvin(args.temperature)
    engine = None if args.engine_temperature is None else celsius_to_kelvin(args.engine_temperature)
    out = None if args.out is None else Path(args.out)
    if out is not None:
        check_writable(out)
    start = not args.no_start
    if args.duty is not None:
        kw = {"engine_temperature": engine} if engine is not None else {}
        if args.recharge_current is not None:
            kw["recharge_current"] = args.recharge_current
        result = duty(
            loaded,
            t,
            args.duty,
            hours=args.hours,
            start=start,
            crank=1.0 if args.crank is None else args.crank,
            **kw,
        )
    else:
        result = attempts(
            loaded,
            t,
            10.0 if args.crank is None else args.crank,
            args.pause,
            args.count,
            args.aid,
            start,
            engine_temperature=engine,
        )
    if out is not None:
        write_result(result, out, extra=_figure(result, args.plot), format=args.table_format)
    s = result.summary
    for note in s["warnings"]:
        warn(note)
    if args.json:
        print_json(s, indent=2)
    else:
        print(_duty_text(s) if args.duty is not None else _attempts_text(s))
    if out is not None and not args.json:
        print(f"\nresults written to {out}/")
    return 0


def _figure(result, plot: bool):
    if not plot:
        return None

    def extra(tmp: Path) -> None:
        from cranksim.plotting.attempts import attempts_figure, duty_figure

        if hasattr(result, "attempts"):
            attempts_figure(result, tmp / "attempts.png")
        else:
            duty_figure(result, tmp / "duty.png")

    return extra


def _attempts_text(s: dict) -> str:
    kind = "whole starts" if s["whole_start"] else "cranking runs"
    head = (
        f"{len(s['attempts'])} attempts at {s['temperature_C']:+g} C ({kind}, "
        f"{s['crank_s']:g} s, {s['pause_s']:g} s pauses): {s['stopped'] or 'all made'}"
    )
    rows = [
        [
            str(a["number"]),
            "-" if a["started"] is None else ("yes" if a["started"] else "no"),
            num(a["mean_crank_speed_rpm"], ".1f"),
            num(a["mean_current_A"], ".0f"),
            num(a["min_battery_voltage_V"], ".2f"),
            f"{a['state_of_charge']:.4f}",
            f"{a['end_C']['winding_C']:.1f}",
            f"{a['end_C']['commutator_C']:.1f}",
            f"{a['end_C']['solenoid_C']:.1f}",
            f"{a['hottest_winding_C']:.1f}",
            a["reason"] or "",
        ]
        for a in s["attempts"]
    ]
    headers = [
        "#",
        "started",
        "speed rpm",
        "current A",
        "min V",
        "SoC",
        "winding C",
        "commutator C",
        "solenoid C",
        "hottest C",
        "why not",
    ]
    return head + "\n" + table(headers, rows)


def _duty_text(s: dict) -> str:
    peak = s["peak_C"]
    rows = [[k[:-2], f"{v:.1f}", f"{s['end_C'][k]:.1f}"] for k, v in peak.items()]
    return (
        f"stop-start duty at {s['temperature_C']:+g} C: {len(s['restarts'])} restarts in "
        f"{s['hours']:g} h, engine {s['engine_temperature_C']:.0f} C\n"
        + table(["node", "highest C", "end C"], rows)
        + f"\ncharge drawn {s['charge_drawn_Ah']:.3f} A h, alternator could return "
        f"{s['recharge_available_Ah']:.3f} A h ({s['recharge_current_A']:g} A): balance "
        f"{s['charge_balance_Ah']:+.3f} A h; state of charge {s['initial_state_of_charge']:.4f}"
        f" -> {s['final_state_of_charge']:.4f}"
    )

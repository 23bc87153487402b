"""The sections of the HTML report about studies: the temperature sweep, the limit
temperature and the whole starts. Each renders what
:class:`~cranksim.studies.report.ReportData` holds (the figures drawn by
:mod:`cranksim.plotting.sweep`); nothing here runs a study."""

from __future__ import annotations

from typing import Any

from cranksim.report.page import _c, _e, _img, _missing, _num, _table
from cranksim.studies.report import START_AIDS, ReportData

__all__ = ["AID_TEXT", "SWEEP_COLUMNS", "limit_section", "start_section", "sweep_section"]

SWEEP_COLUMNS = (
    ("temperature_C", "T [°C]", "{:+g}"),
    ("mean_crank_speed_rpm", "mean speed [rpm]", "{:.1f}"),
    ("min_crank_speed_rpm", "min speed [rpm]", "{:.1f}"),
    ("peak_current_A", "peak I [A]", "{:.0f}"),
    ("mean_current_A", "mean I [A]", "{:.1f}"),
    ("min_battery_voltage_V", "min U battery [V]", "{:.2f}"),
    ("mean_drag_torque_Nm", "mean drag [N m]", "{:.2f}"),
    ("time_to_first_compression_tdc_s", "first TDC [s]", "{:.3f}"),
)
SWEEP_FIGURES = (
    ("sweep_speed.png", "Mean cranking speed against temperature, with the minimum starting speed"),
    ("sweep_current.png", "Peak and mean starter current against temperature"),
    ("sweep_voltage.png", "Lowest battery voltage against temperature"),
    (
        "starter_vs_drag.png",
        "Starter torque available at the minimum starting speed and "
        "the engine's mean drag torque (thesis Figure 5.1)",
    ),
)
AID_TEXT = {"none": "unaided", "glow_plugs": "glow plugs", "intake_heater": "intake heater"}


def _records(df) -> list[dict[str, Any]]:
    from cranksim.studies.sweep import records

    return records(df)


def sweep_section(data: ReportData) -> str:
    """The sweep's table (a badge per point) and its four figures."""
    from cranksim.plotting.run import png_bytes
    from cranksim.plotting.sweep import sweep_figures

    if data.sweep is None:
        return _missing(f"the sweep could not be run: {data.errors.get('sweep')}")
    rows = []
    for r in _records(data.sweep):
        cells = [_e(_num(r.get(c), spec)) for c, _, spec in SWEEP_COLUMNS]
        status = (
            '<span class="badge b-pass">ok</span>'
            if r["status"] == "ok"
            else f'<span class="badge b-fail">failed</span> {_e(r["error"])}'
        )
        rows.append([*cells, status])
    figures = sweep_figures(data.sweep_figures)
    return (
        _table(
            [h for _, h, _ in SWEEP_COLUMNS] + ["status"],
            rows,
            numeric=[True] * len(SWEEP_COLUMNS) + [False],
            raw=True,
        )
        + '<div class="grid">'
        + "".join(_img(png_bytes(figures[n]), n, c) for n, c in SWEEP_FIGURES if n in figures)
        + "</div>"
    )


def limit_section(data: ReportData) -> str:
    """The limit temperature over the sweep's range and the points searched."""
    lo, hi = data.temperatures_C[0], data.temperatures_C[-1]
    res = data.limit
    if res is None:
        return _missing(f"the limit temperature could not be found: {data.errors.get('limit')}")
    if res.status == "found":
        head = (
            f"Starting-limit temperature: <strong>{_e(f'{res.temperature_C:+.2f}')} "
            f"°C</strong>; required starter output power there "
            f"<strong>{_e(f'{res.required_power_kW:.2f}')} kW</strong>."
        )
    elif res.status == "always":
        head = (
            f"<strong>No limit inside {_e(_c(lo))}..{_e(_c(hi))}</strong>: the engine "
            "cranks fast enough over the whole range (the limit lies below it)."
        )
    else:
        head = (
            f"<strong>The engine never reaches its minimum starting speed inside "
            f"{_e(_c(lo))}..{_e(_c(hi))}.</strong>"
        )
    pts = [
        [
            f"{p['temperature_C']:+.2f}",
            f"{p['mean_crank_speed_rpm']:.1f}",
            f"{p['min_speed_rpm']:g}",
            f"{p['margin_rpm']:+.1f}",
            f"{p['mean_drag_torque_Nm']:.2f}",
        ]
        for p in res.points
    ]
    return (
        f'<div class="limit"><p>{head}</p><p>{_e(res.message)}</p></div>'
        f"<p>Searched on the model itself (bracketing, then root finding) over the sweep's "
        f"range {_e(_c(lo))}..{_e(_c(hi))} with the minimum starting speed "
        f"{_e(res.min_speed)}; {res.evaluations} simulations:</p>"
        + _table(
            ["T [°C]", "mean speed [rpm]", "minimum [rpm]", "margin [rpm]", "mean drag [N m]"],
            pts,
            numeric=[True] * 5,
        )
    )


def _start_cells(r: dict[str, Any]) -> list[str]:
    if r["status"] != "ok":
        outcome = f'<span class="badge b-fail">error</span> {_e(r["error"])}'
    elif r["started"]:
        outcome = '<span class="badge b-pass">started</span>'
    else:
        outcome = f'<span class="badge b-fail">no start</span> {_e(r["start_reason"])}'
    return [
        outcome,
        _e(_num(r.get("time_to_idle_s"), "{:.3f}")),
        _e(_num(r.get("time_to_first_fire_s"), "{:.3f}")),
        _e(_num(r.get("misfires"), "{:.0f}")),
    ]


def _start_lines(by: dict, grid: list[float]) -> list[str]:
    """One sentence per aid: down to which grid point it starts, and why not below."""
    lines = []
    for aid in START_AIDS:
        ok = {t for t in grid if by[(aid, t)]["status"] == "ok" and by[(aid, t)]["started"]}
        down = None  # the coldest grid point from which every warmer one starts
        for t in reversed(grid):
            if t not in ok:
                break
            down = t
        text = AID_TEXT[aid].capitalize()
        below = [t for t in grid if down is None or t < down]
        if below:
            r = by[(aid, below[-1])]
            why = r["start_reason"] if r["status"] == "ok" else r["error"]
            no = f"no start at {_c(below[-1])} ({why})"
        if down is None:
            lines.append(f"{text}: {no}, the warmest grid point.")
        elif down == grid[0]:
            lines.append(f"{text}: starts at every grid point, down to {_c(down)}.")
        elif down == grid[-1]:
            lines.append(f"{text}: starts at {_c(down)}, the warmest grid point; {no}.")
        else:
            lines.append(
                f"{text}: starts at every grid point from {_c(grid[-1])} down to {_c(down)}; {no}."
            )
    return lines


def start_section(data: ReportData) -> str:
    """Start outcome and time to idle against temperature, unaided and with glow plugs."""
    from cranksim.plotting.run import png_bytes
    from cranksim.plotting.sweep import start_outcome_figure
    from cranksim.studies.sweep import sweep_groups

    if "starts" in data.not_available:
        return _missing(f"not available for this parameter set: {data.not_available['starts']}")
    df = data.starts
    if df is None:
        return _missing(f"the starts could not be run: {data.errors.get('starts')}")
    shown = df.assign(**{"start.aid": df["start.aid"].map(AID_TEXT)})
    figure = start_outcome_figure(
        sweep_groups(shown),
        int((df["status"] == "failed").sum()),
        title="Whole start from key-on: time to idle (cold-soaked, oil at ambient)",
    )
    by = {(r["start.aid"], r["temperature_C"]): r for r in _records(df)}
    grid = sorted(set(df["temperature_C"].tolist()))
    rows = [
        [_e(f"{t:+g}")] + [cell for aid in START_AIDS for cell in _start_cells(by[(aid, t)])]
        for t in grid
    ]
    head = ["T [°C]"]
    for aid in START_AIDS:
        a = AID_TEXT[aid]
        head += [f"{a}: outcome", f"{a}: to idle [s]", f"{a}: first fire [s]", f"{a}: misfires"]
    pst = data.params.params.start
    glow = (
        "the pre-glow of the glow control's table over the soak temperature"
        if pst.pre_glow_time is None
        else f"{pst.pre_glow_time:g} s pre-glow"
    )
    return (
        f'<div class="limit"><p>{"<br>".join(_e(x) for x in _start_lines(by, grid))}</p></div>'
        "<p>Whole starts from key-on (<code>cranksim start</code>): solenoid pull-in and "
        "pinion engagement, cranking, ignition (Livengood-Wu integral) and Wiebe combustion "
        "per cylinder, key release, run-up to idle under the governor. Cold-soaked (oil and "
        f"walls at the ambient temperature), unaided and with glow plugs ("
        f"{_e(glow)}). A start is complete when the crank "
        f"speed averaged over an engine cycle stays above "
        f"{_e(f'{100 * (1 - pst.idle_tolerance):g}')} % of idle for "
        f"{_e(f'{pst.idle_hold_time:g}')} s; the times are from key-on. Between grid points "
        "the outcome is not simulated; the limit to a 0.25 K bracket: "
        "<code>cranksim limit --criterion start</code>.</p>"
        + _table(head, rows, numeric=[True] + [False, True, True, True] * len(START_AIDS),
                 raw=True, css="compact")  # fmt: skip
        + _img(png_bytes(figure), "start outcome against temperature",
               "Time from key-on to idle (top) and the outcome at every grid point (bottom)")
    )  # fmt: skip

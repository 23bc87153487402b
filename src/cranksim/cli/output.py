"""Text output shared by the command modules: a run's summary and energy audit, the
parameter tables (``params show``/``diff``), cut to the terminal's width."""

from __future__ import annotations

import shutil
import sys
from typing import Any

from cranksim.cli.common import fmt, table


def print_run_summary(loaded, summary: dict[str, Any]) -> None:
    """A run's summary metrics and its energy audit (``cranksim simulate``)."""
    audit = summary.get("energy_audit", {})
    head = {k: v for k, v in summary.items() if k != "energy_audit"}
    print(f"Cranking simulation of {loaded.params.meta.name} ({loaded.origin})\n")
    print(table(["metric", "value"], [[k, fmt(v)] for k, v in head.items()], right=False))
    if not audit:
        return
    chem = audit.get("battery_chemical_J") or 0.0
    rows = []
    for k, v in audit.items():
        share = f"{100 * v / chem:.2f}" if chem and k.endswith("_J") else ""
        if k == "closure_error_fraction":
            share = f"{100 * v:.4f}"
        rows.append([k, fmt(v), share])
    print(
        "\nEnergy audit (battery_chemical_J = losses + work on gas and valve springs + "
        "energy stored at the end)\n"
    )
    print(table(["energy", "value", "% of chemical"], rows, right=False))
    print(
        f"\nclosure error: {audit.get('closure_error_J', float('nan')):.4g} J = "
        f"{100 * audit.get('closure_error_fraction', float('nan')):.4f} % of the "
        "chemical energy"
    )


def source_text(entry: dict[str, Any]) -> str:
    """The source column of a table: the source, else the file of a chain that gave it."""
    if entry.get("source"):
        return entry["source"]
    return f"(in {entry['defined_in']})" if entry.get("defined_in") else ""


def fit_terminal(text: str) -> str:
    """``text`` with its lines cut at the terminal's edge (when stdout is a terminal)."""
    if sys.stdout.isatty():  # --json has them whole
        width = shutil.get_terminal_size().columns
        text = "\n".join(
            ln if len(ln) <= width else ln[: width - 1] + "…" for ln in text.splitlines()
        )
    return text


def parameter_doc(loaded) -> dict[str, dict[str, dict[str, Any]]]:
    """Every value of a set with its SI unit, status and source (``params show``)."""
    from cranksim.params.derive import value_source
    from cranksim.params.schema import field_unit

    doc: dict[str, dict[str, dict[str, Any]]] = {}
    values = loaded.params.model_dump(mode="json")  # not to_dict(): no meta.base_chain here
    for section, entries in values.items():
        if entries is None:
            continue
        doc[section] = {}
        for key, value in entries.items():
            info = value_source(loaded, section, key)
            doc[section][key] = {
                "value": value,
                "unit": field_unit(section, key),
                "status": info["status"],
                "source": info["source"],
            }
            if loaded.is_derived:  # which file of the chain gave it (None: a default)
                doc[section][key]["defined_in"] = info["defined_in"]
    return doc

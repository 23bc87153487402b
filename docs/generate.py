"""Write the generated pages of the documentation site into ``docs/_generated/``.

Run by ``docs/conf.py`` at the start of every Sphinx build (``python docs/build.py`` or
``sphinx-build -W -b html docs OUT``), so that the pages below always describe the code of the
checkout being built; nothing here is committed:

* ``parameters.md``: the parameter reference, from the pydantic models of
  :mod:`cranksim.params.schema` (every field of every section with its type, SI unit, hard
  bounds, typical range with its source, default and description);
* ``cli.md``: the command-line reference, from :func:`cranksim.cli.main.build_parser` (every
  command and sub-command with its ``--help`` text);
* ``validation.md``: the starter characteristic against the thesis's Tables 1-2 and the improved
  starter against the Bosch rows, computed by :mod:`cranksim.studies.validation` (steady-state
  operating points, below a second; no transient simulation), and the cranking-run table
  recorded in the README by ``docs/readme_tables.py``;
* ``getting_started.md``: the README's *Quick start* and *Using it* sections, verbatim;
* ``model/*.md``: one page per module of the physics layer and of the compiled model, with the
  thesis equation numbers each function's docstring cites, then the module documented by
  autodoc (docstrings are the single source);
* ``api/*.md``: the API reference, one page per package.

Run alone: ``python docs/generate.py`` (writes the pages, prints their names).
"""

from __future__ import annotations

import argparse
import ast
import os
import re
import sys
import typing
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
OUT = DOCS / "_generated"

# the physics layer in the order of the system: source, starter, drive, engine, start; a
# module not named here is listed after these (every module of the package gets its page)
PHYSICS_ORDER = [
    "battery",
    "cable",
    "starter",
    "brushes",
    "core_losses",
    "gearing",
    "solenoid",
    "clutch",
    "pinion",
    "kinematics",
    "volumes",
    "reciprocating",
    "compression",
    "thermo",
    "gas",
    "heat_transfer",
    "friction",
    "friction_rings",
    "friction_ring_stribeck",
    "friction_piston",
    "friction_bearings",
    "lubrication",
    "film_temperature",
    "friction_valvetrain",
    "friction_pump",
    "friction_pnh",
    "valvetrain",
    "accessories",
    "oil",
    "ignition",
    "combustion",
    "glow_plug",
    "ecu_supply",
    "evaporation",
    "chamber_wall",
    "thermal_network",
    "starter_thermal",
    "battery_thermal",
]
MODEL_ORDER = [
    "system",
    "submodel",
    "operating",
    "electrical",
    "drivetrain",
    "engine",
    "cylinder_gas",
    "gas_closures",
    "fuel",
    "start_aids",
    "engagement",
    "audit",
    "layouts",
]


def _modules(package: str, order: list[str]) -> list[str]:
    """The modules of ``cranksim.<package>``: those of ``order`` first, the others sorted."""
    found = sorted(
        p.stem for p in (ROOT / "src" / "cranksim" / package).glob("*.py")
        if not p.stem.startswith("_")
    )  # fmt: skip
    return [m for m in order if m in found] + [m for m in found if m not in order]


PHYSICS = _modules("physics", PHYSICS_ORDER)
MODEL = _modules("model", MODEL_ORDER)
# API reference: page title -> modules (documented with autodoc)
API = {
    "params": ("Parameter sets", ["params.loader", "params.schema"]),
    "solve": (
        "Simulation",
        [
            "solve.simulate",
            "solve.chain",
            "solve.start",
            "solve.engagement",
            "solve.cosim",
            "solve.thermal",
            "solve.thermal_run",
            "solve.setup",
            "solve.integrator",
        ],
    ),
    "results": (
        "Results",
        ["results.result", "results.glossary", "results.summary", "results.columns"],
    ),
    "studies": (
        "Studies",
        [
            "studies.characteristic",
            "studies.validation",
            "studies.sweep",
            "studies.limit",
            "studies.limit.criteria",
            "studies.limit.search",
            "studies.limit.result",
            "studies.ignition",
            "studies.start_limit",
            "studies.attempts",
            "studies.duty",
            "studies.runner",
            "studies.results_file",
            "studies.run_table",
            "studies.cluster",
            "studies.montecarlo.spread",
            "studies.montecarlo.sensitivity",
            "studies.montecarlo.study",
            "studies.montecarlo.uncertainty",
            "studies.montecarlo.uncertainty_file",
            "studies.montecarlo.bands",
            "studies.montecarlo.limit_band",
            "studies.montecarlo.drivers",
            "studies.montecarlo.sizing",
            "studies.calibrate",
            "studies.calibrate.data",
            "studies.calibrate.residuals",
            "studies.calibrate.fit",
            "studies.calibrate.result",
            "studies.calibrate.output",
            "studies.measurements",
            "studies.compare_series",
            "studies.report",
        ],
    ),
    "io": (
        "Files and outputs",
        [
            "io.files",
            "io.atomic",
            "io.tables",
            "io.result_folder",
            "io.measurement",
            "io.measurement_files",
            "io.measurement_columns",
            "io.characteristic",
            "io.curves",
            "io.limits",
        ],
    ),
    "plotting": (
        "Plots",
        [
            "plotting.run",
            "plotting.start",
            "plotting.attempts",
            "plotting.sweep",
            "plotting.compare",
            "plotting.audit",
            "plotting.calibrate",
            "plotting.montecarlo",
            "plotting.bands",
        ],
    ),
    "report": (
        "HTML report",
        ["report.html", "report.page", "report.sections", "report.study_sections"],
    ),
    "fmu": ("FMI export", ["fmu.export", "fmu.slave"]),
    "errors": ("Errors and units", ["errors", "units"]),
}

_EQ = r"\(([2-7]\.\d{1,2})\)"
_EQ_RANGE = re.compile(_EQ + r"\s*[-\u2013]\s*" + _EQ)
_EQ_ONE = re.compile(_EQ)
_SECTION = re.compile(r"\bthesis\s+(?:section\s+|ch(?:apter)?\.?\s+)?([2-7](?:\.\d+)+)\b", re.I)


def _write(path: Path, text: str) -> bool:
    """Write ``text`` unless the file already holds it (keeps Sphinx's rebuilds incremental)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.exists() and path.read_text("utf-8") == text:
        return False
    path.write_text(text, "utf-8")
    return True


def _cell(text: object) -> str:
    """A Markdown table cell: one line, ``|`` escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def _number(x: float) -> str:
    return f"{x:.6g}"


# ------------------------------------------------------------------------ parameters
def _type_name(annotation: object) -> str:
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Literal:
        return "one of " + ", ".join(f"`{a}`" for a in args)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        names = [_type_name(a) for a in args if a is not type(None)]
        return " or ".join(names) + (" or none" if type(None) in args else "")
    if origin is list:
        return f"list of {_type_name(args[0])}" if args else "list"
    if origin is typing.Annotated:
        return _type_name(args[0])
    return getattr(annotation, "__name__", str(annotation))


def _bounds(section: str, key: str, field) -> str:
    from cranksim.params import schema

    if typing.get_origin(field.annotation) is list:
        lo, hi = schema.element_bounds(section, key)
        strict = False
        each = "each "
    else:
        lo, hi, strict = schema.field_bounds(section, key)
        each = ""
    if lo is None and hi is None:
        return ""
    left = "" if lo is None else ("(" if strict else "[") + _number(lo)
    right = "" if hi is None else _number(hi) + "]"
    if lo is None:
        return f"{each}<= {right[:-1]}"
    if hi is None:
        return f"{each}{'>' if strict else '>='} {_number(lo)}"
    return f"{each}{left}, {right}"


def _default(field) -> str:
    from pydantic_core import PydanticUndefined

    if field.default_factory is not None:
        return "(section defaults)"
    if field.default is PydanticUndefined:
        return "required"
    if field.default is None:
        return "none"
    if isinstance(field.default, float):
        return _number(field.default)
    if isinstance(field.default, str):
        return f'`"{field.default}"`'
    return f"`{field.default}`"


def parameters_page() -> str:
    from cranksim.params import schema

    lines = [
        "# Parameter reference",
        "",
        "Generated from the pydantic models of `cranksim.params.schema` by `docs/generate.py`",
        "at every build: every field of a parameter file (TOML, one table per section), with",
        "its SI unit, its hard bounds (a value outside is an error; `(` excludes the bound),",
        "its typical range for cranking systems (a value outside loads with a warning,",
        "`cranksim params check --strict` makes it an error) and its default (`required`:",
        "the file must give it). The built-in sets document the source of every value:",
        "`cranksim params show ned-r78m45`.",
        "",
        "Sections: "
        + ", ".join(f"[`[{name}]`](#section-{name})" for name in schema.SECTIONS)
        + ".",
        "",
    ]
    for name, model in schema.SECTIONS.items():
        doc = (model.__doc__ or "").strip()
        if model.__doc__ == schema.Section.__doc__:
            doc = ""
        lines += [f"({'section-' + name})=", f"## `[{name}]`", ""]
        if doc:
            lines += [" ".join(doc.split("\n\n")[0].split()), ""]
        lines += [
            "| field | type | unit | bounds | typical range | default | description |",
            "|---|---|---|---|---|---|---|",
        ]
        for key, field in model.model_fields.items():
            typical = schema.field_typical(name, key) if name in schema.SECTIONS else None
            typ = ""
            if typical is not None:
                (lo, hi), source = typical
                typ = f"{_number(lo)} .. {_number(hi)} ({source})" if source else ""
                typ = typ or f"{_number(lo)} .. {_number(hi)}"
            cells = [
                f"`{key}`",
                _type_name(field.annotation),
                schema.field_unit(name, key) if key in model.model_fields else "",
                _bounds(name, key, field),
                typ,
                _default(field),
                field.description or "",
            ]
            lines.append("| " + " | ".join(_cell(c) for c in cells) + " |")
        lines.append("")
    return "\n".join(lines)


# ------------------------------------------------------------------------ CLI
def _subcommands(parser: argparse.ArgumentParser):
    for action in parser._actions:  # argparse keeps no public list of sub-parsers
        if isinstance(action, argparse._SubParsersAction):
            helps = {a.dest: a.help for a in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, helps.get(name, ""), sub


def cli_page() -> str:
    from cranksim.cli.deprecated import DEPRECATED
    from cranksim.cli.main import GROUPS, build_parser, command_groups

    old = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = "100"  # argparse wraps to the terminal: a fixed width here
    try:
        parser = build_parser()
        commands: list[tuple[str, str, argparse.ArgumentParser, int]] = []

        def walk(p: argparse.ArgumentParser, prefix: str, depth: int) -> None:
            for name, help_, sub in _subcommands(p):
                commands.append((f"{prefix} {name}", help_ or "", sub, depth))
                walk(sub, f"{prefix} {name}", depth + 1)

        walk(parser, parser.prog, 0)
        groups = command_groups(parser)
        group_of = {f"{parser.prog} {n}": g for g, cs in groups.items() for n, _ in cs}
        lines = [
            "# Command-line reference",
            "",
            "Generated from the argument parser (`cranksim.cli.main.build_parser()`) by",
            "`docs/generate.py` at every build: the text below is what `--help` prints.",
            "",
        ]
        for group in groups:
            lines += [f"**{GROUPS.get(group, group)}**", ""]
            lines += ["| command | what it does |", "|---|---|"]
            for full, help_, _, _ in commands:
                top = " ".join(full.split()[:2])
                if group_of.get(top) == group:
                    anchor = "cli-" + full.replace(" ", "-")
                    lines.append(f"| [`{full}`](#{anchor}) | {_cell(help_)} |")
            lines.append("")
        lines += [
            "**Old spellings** (accepted in this version with a warning on stderr, "
            "`cranksim: warning: --x is deprecated, use --y`; they go in the next):",
            "",
            "| command | old | new |",
            "|---|---|---|",
            *(f"| `{d.command}` | `{d.old}` | `{d.new}` |" for d in DEPRECATED),
            "",
            "An option and a `--set` of the same parameter (`--temperature` and `--set "
            "conditions.temperature=...`, `--duration` and `--set simulation.duration=...`, "
            "`--stiff-source` and `--set models.battery=...`, `--no-solenoid` and `--set "
            "solenoid.enabled=...`): the option wins, with a warning naming both; the same "
            "`--set` key twice: the last wins, with a warning.",
        ]
        lines += ["", f"## `{parser.prog}`", "", "```text", parser.format_help().rstrip(), "```"]
        for full, help_, sub, depth in commands:
            anchor = "cli-" + full.replace(" ", "-")
            lines += [
                "",
                f"({anchor})=",
                f"{'#' * (3 + min(depth, 1))} `{full}`",
                "",
                _cell(help_[:1].upper() + help_[1:]) + ".",
                "",
                "```text",
                sub.format_help().rstrip(),
                "```",
            ]
        return "\n".join(lines) + "\n"
    finally:
        if old is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = old


# ------------------------------------------------------------------------ README sections
def readme_section(heading: str, text: str | None = None) -> str:
    """The README section under ``heading`` (its heading line included), up to the next
    heading of the same or a higher level."""
    text = (ROOT / "README.md").read_text("utf-8") if text is None else text
    level = len(heading) - len(heading.lstrip("#"))
    lines = text.splitlines()
    try:
        start = lines.index(heading)
    except ValueError:
        raise SystemExit(f"docs/generate.py: README.md has no heading {heading!r}") from None
    end = len(lines)
    for i in range(start + 1, len(lines)):
        m = re.match(r"^(#+) ", lines[i])
        if m and len(m.group(1)) <= level:
            end = i
            break
    return "\n".join(lines[start:end]).rstrip() + "\n"


#: a README link to a repository file that is not a page of the site (a data file, a folder)
_REPO_LINK = re.compile(r"\[([^\]]+)\]\(((?:src|tests|benchmarks|examples)/[^)]*?)\)")


def docs_links(text: str, depth: int) -> str:
    """README text for a generated page ``depth`` folders below ``docs/``: the README links
    the docs pages by their path in the repository (``docs/start.md``); links to other
    repository files (``tests/reference/...``, ``src/...``) keep their text only (the site
    has no page for them; the text names the path)."""
    text = text.replace("](docs/", "](" + "../" * depth)
    return _REPO_LINK.sub(lambda m: m.group(0) if m.group(2).endswith(".rst") else m.group(1), text)


def _examples() -> list[Path]:
    return sorted((ROOT / "examples").glob("[0-9]*.py"))


def getting_started_page() -> str:
    using = readme_section("## Using it")
    # the README links the examples by their path; here they link to their gallery pages
    # (sphinx-gallery writes _generated/examples/<script>.rst, docs/conf.py)
    for path in _examples():
        using = using.replace(f"](examples/{path.name})", f"](examples/{path.stem}.rst)")
    using = using.replace("](examples/)", "](examples/index.rst)")
    using = docs_links(using, 1)
    return "\n".join(
        [
            "# Getting started",
            "",
            "From the README (the same text: `docs/generate.py` copies these sections at every",
            "build). The documentation itself builds with `python docs/build.py` (see",
            "[the home page](../index.md)).",
            "",
            readme_section("## Quick start"),
            using,
        ]
    )


def validation_page() -> str:
    from cranksim.studies.validation import (
        markdown_characteristic_table,
        markdown_supplier_table,
    )

    def shift(section: str) -> str:  # README level 3 -> level 2 on this page
        return re.sub(r"^###", "##", section, flags=re.M)

    runs = shift(readme_section("### Cranking runs against the thesis (sections 5.3.2, 6.4 and 7)"))
    return "\n".join(
        [
            "# Validation",
            "",
            "`cranksim validate` runs these comparisons as pass/fail cases. The two starter",
            "tables are computed by this build from the code being documented",
            "(`cranksim.studies.validation.markdown_characteristic_table()` and",
            "`markdown_supplier_table()`, steady-state operating points); the cranking-run",
            "table is the README's, recorded by `python docs/readme_tables.py` (20 s transient",
            "runs, which the documentation build does not run).",
            "",
            "## Starter characteristic against the thesis (section 3.8, Tables 1 and 2)",
            "",
            "Tolerances: 3 % in current, power and speed under load, 0.15 V in voltage, 5 % at",
            'no load. "thesis" is the thesis\'s own model column, "Bosch" the supplier\'s',
            "measurement; the errors are cranksim against the thesis model.",
            "",
            markdown_characteristic_table(),
            "## The improved starter across temperature (Bosch rows of Tables 1-2)",
            "",
            "`ned-r78m45-improved` on the supplier's bench supply (`r78m45-bench`) against the",
            "Bosch rows at both temperatures (tolerance 5 % in current, voltage, power and",
            "speed; the README discusses the one row beyond it).",
            "",
            markdown_supplier_table(),
            runs,
        ]
    )


# ------------------------------------------------------------------------ model and API pages
def _docstrings(module_path: Path) -> tuple[str, list[tuple[str, str]]]:
    """(module docstring, [(function or class name, docstring)]) read from the source."""
    tree = ast.parse(module_path.read_text("utf-8"))
    members = []
    for node in tree.body:
        if isinstance(node, ast.FunctionDef | ast.ClassDef) and not node.name.startswith("_"):
            members.append((node.name, ast.get_docstring(node) or ""))
    return ast.get_docstring(tree) or "", members


def equations_cited(doc: str) -> list[str]:
    """Thesis equation numbers (``(4.9)``, ranges ``(4.9)-(4.11)``) and thesis sections
    (``thesis 4.4.1.3``) a docstring cites, in order, each once.

    >>> equations_cited("Thesis eqs. (4.9)-(4.11); (3.13) as in thesis 3.7.3; (3.13)")
    ['(4.9)-(4.11)', '(3.13)', '3.7.3']
    """
    found: list[tuple[int, str]] = []
    taken: list[tuple[int, int]] = []
    for m in _EQ_RANGE.finditer(doc):
        found.append((m.start(), f"({m.group(1)})-({m.group(2)})"))
        taken.append(m.span())
    for m in _EQ_ONE.finditer(doc):
        if not any(a <= m.start() < b for a, b in taken):
            found.append((m.start(), f"({m.group(1)})"))
    for m in _SECTION.finditer(doc):
        found.append((m.start(1), m.group(1)))
    out: list[str] = []
    for _, s in sorted(found):
        if s not in out:
            out.append(s)
    return out


def _module_page(package: str, name: str, *, heading_prefix: str = "") -> str:
    mod = f"cranksim.{package}.{name}"
    doc, members = _docstrings(ROOT / "src" / "cranksim" / package / f"{name}.py")
    title = (doc.splitlines() or [mod])[0].rstrip(".")
    lines = [f"# {heading_prefix}{title}", "", f"Module `{mod}`.", ""]
    cited = equations_cited(doc)
    if cited:
        lines += ["Thesis equations and sections cited by the module: " + ", ".join(cited), ""]
    rows = [(n, equations_cited(d), (d.splitlines() or [""])[0]) for n, d in members]
    if rows:
        lines += ["| function | what it computes | thesis equations cited |", "|---|---|---|"]
        for n, eqs, summary in rows:
            lines.append(f"| {{py:obj}}`~{mod}.{n}` | {_cell(summary)} | {', '.join(eqs)} |")
        lines.append("")
    lines += ["```{eval-rst}", f".. automodule:: {mod}", "   :members:", "```", ""]
    return "\n".join(lines)


def model_pages() -> dict[str, str]:
    pages: dict[str, str] = {}
    toc_physics = []
    for name in PHYSICS:
        pages[f"model/physics_{name}.md"] = _module_page("physics", name)
        toc_physics.append(f"physics_{name}")
    toc_model = []
    for name in MODEL:
        pages[f"model/system_{name}.md"] = _module_page("model", name)
        toc_model.append(f"system_{name}")
    overview = readme_section("## The model in one page")
    overview = overview.replace("## The model in one page", "## The model in one table", 1)
    overview = re.sub(r"^###", "##", overview, flags=re.M)
    overview = docs_links(overview, 2)
    pages["model/index.md"] = "\n".join(
        [
            "# The model",
            "",
            "Page by page, in the order of the system: each page lists the functions of one",
            "module with the thesis equations their docstrings cite, then documents the",
            "module from its docstrings (equation, units, reference, example). Layer 1, the",
            "physics, is one pure function per relation (compiled with numba); layer 3, the",
            "compiled system, assembles them into states, right-hand side and events.",
            "",
            overview,
            "```{toctree}",
            ":caption: Layer 1 - physics",
            ":maxdepth: 1",
            "",
            *toc_physics,
            "```",
            "",
            "```{toctree}",
            ":caption: Layer 3 - the compiled system",
            ":maxdepth: 1",
            "",
            *toc_model,
            "```",
            "",
        ]
    )
    return pages


def api_pages() -> dict[str, str]:
    import cranksim

    pages: dict[str, str] = {}
    rows = []
    for name in cranksim._API:
        mod = cranksim._API[name]
        rows.append(f"| `cranksim.{name}` | {{py:obj}}`{mod}.{name}` |")
    toc = []
    for key, (title, modules) in API.items():
        lines = [f"# {title}", "", "```{toctree}", ":maxdepth: 1", ""]
        for m in modules:
            page = "cranksim_" + m.replace(".", "_")
            base = ROOT / "src" / "cranksim" / m.replace(".", "/")
            path = base / "__init__.py" if base.is_dir() else base.with_suffix(".py")  # a package
            doc, _ = _docstrings(path)
            summary = (doc.splitlines() or [m])[0].rstrip(".")
            pages[f"api/{page}.md"] = "\n".join(
                [
                    f"# `cranksim.{m}`",
                    "",
                    summary + ".",
                    "",
                    "```{eval-rst}",
                    f".. automodule:: cranksim.{m}",
                    "   :members:",
                    "```",
                    "",
                ]
            )
            lines.append(page)
        lines += ["```", ""]
        pages[f"api/{key}.md"] = "\n".join(lines)
        toc.append(key)
    pages["api/index.md"] = "\n".join(
        [
            "# API reference",
            "",
            "The package `cranksim` re-exports its public functions lazily (`import cranksim`",
            "stays cheap; numba, Dask and matplotlib load when a function needs them):",
            "",
            "| name | defined in |",
            "|---|---|",
            *rows,
            "",
            "The physics layer and the compiled model are documented on [the model pages]"
            "(../model/index.md). SI units inside (kelvin, rad/s); display units only in names",
            "such as `crank_speed_rpm`.",
            "",
            "```{toctree}",
            ":maxdepth: 1",
            "",
            *toc,
            "```",
            "",
        ]
    )
    return pages


def generate(out: Path = OUT) -> list[Path]:
    """Write every generated page under ``out``; remove stale ones. The paths written."""
    src = ROOT / "src"
    if str(src) not in sys.path:
        sys.path.insert(0, str(src))
    pages = {
        "parameters.md": parameters_page(),
        "cli.md": cli_page(),
        "validation.md": validation_page(),
        "getting_started.md": getting_started_page(),
        **model_pages(),
        **api_pages(),
    }
    for rel, text in pages.items():
        _write(out / rel, text)
    for old in out.rglob("*.md"):
        if old.relative_to(out).as_posix() not in pages:
            old.unlink()
    return [out / rel for rel in pages]


if __name__ == "__main__":
    for p in generate():
        print(p.relative_to(ROOT))

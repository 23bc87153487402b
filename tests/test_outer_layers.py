"""The outer layers import downwards only (issue 18 item 4): studies draw nothing (no
matplotlib, no plotting, no report), io knows no results and no parameter schema, results
write nothing (no io), the command line calls the public API, not the compiled model.
Checked on the source of every module (every import statement, also the ones inside
functions), so that a lazy import cannot hide a wrong direction."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "cranksim"
#: package -> the packages it must not import
FORBIDDEN = {
    "studies": ("cranksim.plotting", "cranksim.report", "matplotlib"),
    "io": (
        "cranksim.results",
        "cranksim.params",
        "cranksim.studies",
        "cranksim.model",
        "cranksim.solve",
        "cranksim.plotting",
        "cranksim.report",
    ),
    "results": ("cranksim.io", "cranksim.studies", "cranksim.plotting", "cranksim.report"),
    "plotting": ("cranksim.report",),
    "cli": ("cranksim.model",),
}
#: modules exempted from the rules (none: the Monte Carlo study became a package that
#: returns data)
PENDING: set[str] = set()


def _imports(path: Path) -> list[tuple[int, str]]:
    out = []
    for node in ast.walk(ast.parse(path.read_text("utf-8"))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.append((node.lineno, node.module))
    return out


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_imports_run_downwards(package):
    wrong = []
    for path in sorted((SRC / package).rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel in PENDING:
            continue
        for line, name in _imports(path):
            if any(name == f or name.startswith(f + ".") for f in FORBIDDEN[package]):
                wrong.append(f"{rel}:{line} imports {name}")
    assert not wrong, "\n".join(wrong)


def test_the_checker_sees_a_lazy_import(tmp_path):
    module = tmp_path / "m.py"
    module.write_text("def f():\n    from cranksim.plotting.run import plot_result\n")
    assert _imports(module) == [(2, "cranksim.plotting.run")]

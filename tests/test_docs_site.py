"""The documentation site: it builds with warnings as errors, every internal link resolves,
the generated references say what the code says, and the index renders in headless Chromium.

The site is built once per test session into a temporary folder with ``docs/build.py`` (the
command the README names; Sphinx ``-W --keep-going``), in a subprocess, so the test works
alone and from a clean clone (the generated pages go to the gitignored ``docs/_generated``);
a site that ``docs/build.py`` built into ``docs/_build/html`` from the sources as they are
(its stamp) is read instead, as in the CI, which builds it just before the suite.
The link check crawls every built HTML file: each ``href``/``src`` to a local file must name
a file that exists, and each ``#fragment`` an ``id`` (or ``name``) in its target page; a
negative control shows the crawler catches a broken file link and a broken anchor. Chromium
(Debian packages chromium and chromium-driver, installed by .ci/run) loads the index, a model
page and the search page; it logs every console message on stderr as a ``CONSOLE`` line with
``--enable-logging=stderr``, and any such line is a failure. It also opens the example gallery
(sphinx-gallery, which runs the scripts of ``examples/`` during the build) at a laptop's width,
1280 px, and reports what a reader sees there: the navigation sidebar and its links, and every
image with the size it loaded at (``naturalWidth``, 0 for an image that did not load).
"""

from __future__ import annotations

import argparse
import ast
import csv
import html
import json
import os
import re
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = Path("/usr/bin/chromium")
needs_chromium = pytest.mark.skipif(
    not CHROMIUM.exists(),
    reason="headless Chromium not installed (/usr/bin/chromium missing): "
    "apt-get install -y chromium chromium-driver (.ci/run installs it)",
)
URL_ATTRIBUTES = ("href", "src", "srcset", "data", "poster")
EXTERNAL = ("http:", "https:", "mailto:", "ftp:", "data:", "javascript:")


# ---- the crawler --------------------------------------------------------------------------------
class _Page(HTMLParser):
    """The ids/names a page defines, the URLs it references, and its tables as text."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.ids: set[str] = set()
        self.urls: list[tuple[str, str, str]] = []  # (tag, attribute, value)
        self.tables: list[list[list[str]]] = []
        self.text: list[str] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag, attrs):
        for name, value in attrs:
            if name in ("id", "name") and value:
                self.ids.add(value)
            if name in URL_ATTRIBUTES and value is not None:
                if name == "srcset":
                    for part in value.split(","):
                        if part.strip():
                            self.urls.append((tag, name, part.split()[0]))
                else:
                    self.urls.append((tag, name, value))
        if tag == "table":
            self.tables.append([])
        elif tag == "tr" and self.tables:
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None and self.tables:
            if not self.tables[-1]:
                self.tables[-1].append([])
            self.tables[-1][-1].append(" ".join("".join(self._cell).split()))
            self._cell = None

    def handle_data(self, data):
        self.text.append(data)
        if self._cell is not None:
            self._cell.append(data)


def parse(path: Path) -> _Page:
    page = _Page()
    page.feed(path.read_text("utf-8"))
    return page


def broken_links(site: Path) -> tuple[list[str], int]:
    """Every local link of the HTML files under ``site`` that does not resolve, and the
    number of local links checked."""
    pages = {p.resolve(): parse(p) for p in site.rglob("*.html")}
    problems: list[str] = []
    checked = 0
    for path, page in pages.items():
        for tag, attr, value in page.urls:
            v = value.strip()
            if not v or v.lower().startswith(EXTERNAL):
                continue
            parts = urlsplit(v)
            if parts.scheme or parts.netloc:
                problems.append(f"{path.relative_to(site.resolve())}: <{tag} {attr}={v!r}>")
                continue
            checked += 1
            target = (path.parent / unquote(parts.path)).resolve() if parts.path else path
            where = f"{path.relative_to(site.resolve())}: <{tag} {attr}={v!r}>"
            if target.is_dir():
                target = target / "index.html"
            if not target.is_file():
                problems.append(f"{where}: no file {target}")
                continue
            if parts.fragment:
                ids = pages[target].ids if target in pages else set()
                if target.suffix == ".html" and unquote(parts.fragment) not in ids:
                    problems.append(f"{where}: no id {parts.fragment!r} in {target.name}")
    return problems, checked


def _docs_build():
    """docs/build.py as a module (it imports Sphinx only to build)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("docs_build", ROOT / "docs" / "build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


#: every test of the site runs on one pytest-xdist worker (``--dist loadgroup`` in
#: pyproject.toml): that worker builds the site while the others run the rest of the suite,
#: instead of a second worker waiting idle on the build's lock
pytestmark = pytest.mark.xdist_group("docs-site")


# ---- the build ----------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def site(tmp_path_factory) -> Path:
    """The site, built once per test session with ``docs/build.py`` (warnings are errors),
    or the one in ``docs/_build/html`` when that is a successful build of the sources as they
    are (``docs/build.py``'s ``is_built``: the CI builds the site before the suite).

    Under pytest-xdist every worker asks for it: the first builds it into a folder the
    workers share (the parent of their base temporary folders) under a file lock, the others
    wait and reuse it (the build's exit status and log are kept beside it)."""
    import fcntl
    import json

    built_there = ROOT / "docs" / "_build" / "html"
    if _docs_build().is_built(built_there):
        return built_there

    base = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        base = base.parent  # shared by the workers of this session
    out = base / "docs-site" / "html"
    record = base / "docs-site" / "build.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(base / "docs-site.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not record.exists():
            env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
            proc = subprocess.run(
                [sys.executable, str(ROOT / "docs" / "build.py"), str(out)],
                capture_output=True,
                text=True,
                timeout=900,
                env=env,
                cwd=ROOT,
            )
            log = f"{proc.stdout[-4000:]}\n{proc.stderr[-6000:]}"
            record.write_text(json.dumps({"returncode": proc.returncode, "log": log}))
        built = json.loads(record.read_text())
    assert built["returncode"] == 0, (
        f"docs build failed ({built['returncode']}; warnings are errors):\n{built['log']}"
    )
    return out


def test_a_site_is_reused_only_when_built_from_these_sources(tmp_path):
    build = _docs_build()
    assert build.is_built(tmp_path) is False  # nothing there
    (tmp_path / "index.html").write_text("<html></html>")
    stamp = tmp_path / build.STAMP
    stamp.write_text(json.dumps({"sources": build.sources_digest()}))
    assert build.is_built(tmp_path) is True
    stamp.write_text(json.dumps({"sources": "0" * 64}))  # built from other sources
    assert build.is_built(tmp_path) is False
    stamp.write_text("{not json")
    assert build.is_built(tmp_path) is False


def test_site_has_every_section(site):
    for rel in (
        "index.html",
        "_generated/getting_started.html",
        "_generated/examples/index.html",
        "_generated/model/index.html",
        "_generated/parameters.html",
        "_generated/cli.html",
        "_generated/validation.html",
        "_generated/api/index.html",
        "notes.html",
        "physics_conventions.html",
        "search.html",
    ):
        assert (site / rel).is_file(), rel
    index = parse(site / "index.html")
    linked = {urlsplit(v).path for _, a, v in index.urls if a == "href"}
    for rel in (
        "_generated/parameters.html",
        "_generated/cli.html",
        "_generated/api/index.html",
        "_generated/examples/index.html",
    ):
        assert rel in linked, f"the index does not link {rel}"


def test_every_internal_link_resolves(site):
    problems, checked = broken_links(site)
    assert checked > 1000, f"only {checked} local links: did the crawler read the pages?"
    assert problems == [], "\n".join(problems[:50])


def test_link_check_catches_broken_links(tmp_path):
    """Negative control: a missing file, a missing anchor and a good link in a tiny site."""
    (tmp_path / "sub").mkdir()
    (tmp_path / "a.html").write_text(
        '<html><body id="top"><a href="sub/b.html#here">ok</a>'
        '<a href="sub/b.html#gone">bad anchor</a><a href="missing.html">bad file</a>'
        '<img src="sub/pic.png"><a href="#top">self</a>'
        '<a href="https://example.org/x.html">external</a></body></html>'
    )
    (tmp_path / "sub" / "b.html").write_text('<html><body><p id="here">x</p></body></html>')
    problems, checked = broken_links(tmp_path)
    assert checked == 5
    assert len(problems) == 3, problems
    assert any("'sub/b.html#gone'" in p and "no id 'gone'" in p for p in problems)
    assert any("missing.html" in p and "no file" in p for p in problems)
    assert any("sub/pic.png" in p for p in problems)


def test_resources_are_local(site):
    """An offline site: nothing is loaded from elsewhere (scripts, styles, images)."""
    for path in site.rglob("*.html"):
        for tag, attr, value in parse(path).urls:
            if attr == "src" or (tag == "link" and attr == "href"):
                assert not value.lower().startswith(("http:", "https:", "//")), (path, value)


# ---- the generated references -------------------------------------------------------------------
def _rows(page: _Page) -> list[list[str]]:
    return [row for table in page.tables for row in table]


def test_parameter_reference_lists_every_field(site):
    from cranksim.params import fields, schema

    page = parse(site / "_generated" / "parameters.html")
    rows = _rows(page)
    header = rows[0]
    assert header == [
        "field",
        "type",
        "unit",
        "bounds",
        "typical range",
        "default",
        "description",
    ]
    by_section: dict[str, list[list[str]]] = {}
    current = iter(schema.SECTIONS)
    section = None
    for row in rows:
        if row == header:
            section = next(current)
            by_section[section] = []
        else:
            by_section[section].append(row)
    assert list(by_section) == list(schema.SECTIONS)
    n = 0
    for name, model in schema.SECTIONS.items():
        table = {r[0]: r for r in by_section[name]}
        assert list(table) == list(model.model_fields), name
        for key, field in model.model_fields.items():
            row = table[key]
            assert row[2] == schema.field_unit(name, key), (name, key)
            assert row[6] == " ".join((field.description or "").split()), (name, key)
            n += 1
    assert n >= 120  # every field of every section (127 in the schema of issue 14)
    # spot checks against the schema's literal values (params/schema.py)
    battery = {r[0]: r for r in by_section["battery"]}
    assert battery["u0_ref"][2:5] == ["V", "[0, 1000]", f"6 .. 30 ({fields.BATTERIES})"]
    assert battery["u0_ref"][5] == "required"
    assert battery["capacity"][5] == "80"
    starter = {r[0]: r for r in by_section["starter"]}
    assert starter["kt_load_ref"][3] == "(0, 100]"  # strict lower bound
    engine = {r[0]: r for r in by_section["engine"]}
    assert engine["ring_widths"][3] == "each [0, 0.02]"  # list elements bounded
    models = {r[0]: r for r in by_section["models"]}
    assert models["battery"][1] == "one of thesis, bench, stiff, thevenin_rc"
    assert models["battery"][5] == '"thesis"'  # a TOML string default
    assert {r[0]: r for r in by_section["meta"]}["description"][5] == '""'


def _commands(parser: argparse.ArgumentParser, prefix: str):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield f"{prefix} {name}", sub
                yield from _commands(sub, f"{prefix} {name}")


def test_cli_reference_has_every_command_and_option(site):
    from cranksim.cli.main import build_parser

    page = parse(site / "_generated" / "cli.html")
    text = " ".join("".join(page.text).split())
    parser = build_parser()
    commands = list(_commands(parser, parser.prog))
    assert len(commands) >= 14  # params list/show/check + 11 top-level commands
    for full, sub in commands:
        assert f"cli-{full.replace(' ', '-')}" in page.ids, full
        assert f"usage: {full}" in text, full
        for action in sub._actions:
            for opt in action.option_strings:
                assert opt in text, (full, opt)


def test_validation_tables_carry_the_thesis_values(site):
    """The thesis columns of the generated table are the thesis's Tables 1-2 (the data file
    the validation reads, src/cranksim/data/thesis_starter_characteristic.csv)."""
    rows = _rows(parse(site / "_generated" / "validation.html"))
    header = rows[0]
    assert header[:4] == ["T [C]", "load [N m]", "I cranksim [A]", "I thesis [A]"]
    table = {(float(r[0]), float(r[1])): r for r in rows[1:11]}
    data = ROOT / "src" / "cranksim" / "data" / "thesis_starter_characteristic.csv"
    with data.open(newline="") as f:
        published = [r for r in csv.DictReader(f) if r["source"] == "thesis_model"]
    assert len(published) == 10  # 5 loads x 2 temperatures
    col = {h: i for i, h in enumerate(header)}
    for rec in published:
        row = table[(float(rec["temperature_C"]), float(rec["load_torque_Nm"]))]
        # the page prints 1 decimal for I, 2 for U, 0 for n: half a unit of the last digit
        assert float(row[col["I thesis [A]"]]) == pytest.approx(float(rec["current_A"]), abs=0.051)
        assert float(row[col["U thesis [V]"]]) == pytest.approx(
            float(rec["input_voltage_V"]), abs=0.0051
        )
        assert float(row[col["n thesis [rpm]"]]) == pytest.approx(
            float(rec["output_speed_rpm"]), abs=0.51
        )
        # cranksim within the validation's tolerance of the thesis model: 3 % under load,
        # 5 % at no load (studies/validation.py, README)
        tol = 0.05 if float(rec["load_torque_Nm"]) == 0 else 0.03
        assert float(row[col["I cranksim [A]"]]) == pytest.approx(float(rec["current_A"]), rel=tol)
    # the supplier table and the README's cranking-run table follow
    assert any(r[:2] == ["+20", "5"] and "I Bosch [A]" not in r for r in rows[11:])
    assert any("thesis measurement" in " ".join(r) for r in rows)


def test_model_pages_cite_thesis_equations(site):
    physics = sorted(
        p.stem
        for p in (ROOT / "src" / "cranksim" / "physics").glob("*.py")
        if not p.stem.startswith("_")
    )
    for name in physics:
        assert (site / "_generated" / "model" / f"physics_{name}.html").is_file(), name
    page = parse(site / "_generated" / "model" / "physics_compression.html")
    rows = {r[0]: r for r in _rows(page)}
    # physics/compression.py: polytropic_pressure cites thesis eq. (4.9)
    assert rows["polytropic_pressure"][2] == "(4.9)"
    assert rows["cylinder_pressure"][2] == "(4.9)-(4.11)"
    text = "".join(page.text)
    assert "cranksim.physics.compression.polytropic_pressure" in " ".join(page.ids)
    assert "246228.9" in text  # the docstring's example, from the docstring
    starter = {
        r[0]: r for r in _rows(parse(site / "_generated" / "model" / "physics_starter.html"))
    }
    assert any("(3.13)" in r[2] for r in starter.values())  # Kt(T), thesis eq. (3.13)


def test_getting_started_has_the_readme_commands(site):
    page = parse(site / "_generated" / "getting_started.html")
    text = "".join(page.text)
    assert "pip install . && cranksim simulate" in text
    assert 'pip install ".[test]" && python -m pytest' in text
    # the README's links to the scripts lead to their gallery pages
    linked = {urlsplit(v).path for _, a, v in page.urls if a == "href"}
    assert "examples/01_simulate_and_plot.html" in linked
    assert "examples/index.html" in linked


def test_start_page_describes_every_start_parameter():
    """docs/start.md names every field of [solenoid], [pinion] and [start], and the index
    links it (the page is written by hand; this keeps it in step with the schema)."""
    from cranksim.params import schema

    text = (ROOT / "docs" / "start.md").read_text("utf-8")
    for section in ("solenoid", "pinion", "start"):
        assert f"### `[{section}]`" in text, section
        for key in schema.SECTIONS[section].model_fields:
            assert f"`{key}`" in text, f"docs/start.md does not describe {section}.{key}"
    assert "\nstart\n" in (ROOT / "docs" / "index.md").read_text("utf-8")  # in the toctree


def test_site_has_the_start_page(site):
    page = parse(site / "start.html")
    assert "The whole start: key-on to idle" in "".join(page.text)
    linked = {urlsplit(v).path for _, a, v in parse(site / "index.html").urls if a == "href"}
    assert "start.html" in linked
    getting_started = {
        urlsplit(v).path
        for _, a, v in parse(site / "_generated" / "getting_started.html").urls
        if a == "href"
    }
    assert "../start.html" in getting_started  # the README's link, rewritten for the site


def test_readme_names_the_docs_command():
    readme = (ROOT / "README.md").read_text("utf-8")
    assert "python docs/build.py" in readme


# ---- Chromium -----------------------------------------------------------------------------------
def _chromium(url: str, tmp: Path, *extra: str) -> tuple[str, str]:
    profile = tmp / "chromium-profile"
    profile.mkdir(exist_ok=True)
    cmd = [str(CHROMIUM), "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
           "--no-first-run", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--disable-extensions", f"--user-data-dir={profile}",
           "--allow-file-access-from-files", "--enable-logging=stderr", "--v=0",
           "--virtual-time-budget=5000", *extra, "--dump-dom", url]  # fmt: skip
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, f"chromium failed ({proc.returncode}):\n{proc.stderr[-3000:]}"
    return proc.stdout, proc.stderr


def _console(stderr: str) -> list[str]:
    return [ln for ln in stderr.splitlines() if ":CONSOLE" in ln or "Uncaught" in ln]


@needs_chromium
def test_index_renders_in_chromium(site, tmp_path):
    dom, stderr = _chromium((site / "index.html").as_uri(), tmp_path)
    assert _console(stderr) == []
    assert "<title>cranksim" in dom
    assert "Parameter reference" in dom and "Command-line reference" in dom
    dom, stderr = _chromium(
        (site / "_generated" / "model" / "physics_starter.html").as_uri(), tmp_path
    )
    assert _console(stderr) == []
    assert "Permanent-magnet DC starter motor" in dom


@needs_chromium
def test_search_runs_in_chromium(site, tmp_path):
    """The search page's script runs offline and finds the compression page."""
    dom, stderr = _chromium((site / "search.html").as_uri() + "?q=polytropic", tmp_path)
    assert _console(stderr) == []
    assert re.search(r'href="[^"]*physics_compression\.html', dom), dom[-3000:]


@needs_chromium
def test_chromium_check_catches_script_errors(tmp_path):
    """Negative control: a page with a script error logs a console line."""
    bad = tmp_path / "bad.html"
    bad.write_text("<!DOCTYPE html><html><body><script>undefinedFunction();</script></body></html>")
    _, stderr = _chromium(bad.as_uri(), tmp_path)
    assert any("undefinedFunction" in ln for ln in _console(stderr))


# ---- the example gallery ------------------------------------------------------------------------
EXAMPLES = ROOT / "examples"
GALLERY = "_generated/examples"
VIEWPORT = (1280, 900)  # [px] a laptop's browser window
PROBE = """<!DOCTYPE html><html><body><pre id="probe">pending</pre>%s<script>
window.addEventListener("load", () => {
  const out = {};
  for (const frame of document.querySelectorAll("iframe")) {
    const d = frame.contentDocument, w = frame.contentWindow;
    const seen = (el) => {
      const r = el.getBoundingClientRect(), st = w.getComputedStyle(el);
      return r.width > 0 && r.height > 0 && st.visibility !== "hidden";
    };
    const box = (el) => { const r = el.getBoundingClientRect();
                          return {left: r.left, width: r.width, height: r.height}; };
    out[frame.dataset.page] = {
      width: w.innerWidth, height: w.innerHeight,
      navs: [...d.querySelectorAll("nav, aside, [role=navigation]")].filter(seen).map(
        (el) => ({...box(el), links: [...el.querySelectorAll("a[href]")].filter(seen)
                                                                        .map((a) => a.href)})),
      images: [...d.images].map((i) => ({src: i.src, alt: i.alt, cls: i.className,
                                         natural: i.naturalWidth, shown: i.width})),
    };
  }
  document.getElementById("probe").textContent = JSON.stringify(out);
});
</script></body></html>"""


def _see(pages: dict[str, Path], tmp: Path) -> dict[str, dict]:
    """What a reader sees on each page at the laptop width: one headless Chromium loads them
    all, each in a frame of VIEWPORT px, and reports per page its visible navigation elements
    (nav/aside: position, size, the URLs of their visible links) and its images (URL, alt
    text, class, naturalWidth, displayed width)."""
    w, h = VIEWPORT
    frames = "".join(
        f'<iframe data-page="{name}" src="{path.as_uri()}" width="{w}" height="{h}"></iframe>'
        for name, path in pages.items()
    )
    probe = tmp / "probe.html"
    probe.write_text(PROBE % frames, "utf-8")
    dom, stderr = _chromium(probe.as_uri(), tmp, f"--window-size={w + 40},{h + 40}")
    assert _console(stderr) == [], _console(stderr)
    m = re.search(r'<pre id="probe">(.*?)</pre>', dom, re.S)
    assert m and m.group(1) != "pending", dom[-2000:]
    return json.loads(html.unescape(m.group(1)))


def _sidebar(seen: dict) -> set[str]:
    """The visible links of the page's navigation sidebar: a visible nav/aside at the left
    edge (in the left third of the window) at least half the window high; empty if none."""
    links: set[str] = set()
    for nav in seen["navs"]:
        if nav["left"] < seen["width"] / 3 and nav["height"] >= seen["height"] / 2:
            links |= {urlsplit(u).path for u in nav["links"]}
    return links


def _figures(seen: dict, min_width: float = 400) -> list[dict]:
    """The gallery figures of a page that loaded and are shown at a readable width [px]."""
    return [
        i
        for i in seen["images"]
        if "sphx-glr-single-img" in i["cls"] and i["natural"] > 0 and i["shown"] >= min_width
    ]


def _toctree_pages(site: Path) -> list[Path]:
    """The built pages of the index's toctree (docs/index.md), the site's sections."""
    text = (ROOT / "docs" / "index.md").read_text("utf-8")
    block = text.split("```{toctree}", 1)[1].split("```", 1)[0]
    entries = [ln.strip() for ln in block.splitlines() if ln.strip() and ":" not in ln]
    return [site / f"{e}.html" for e in entries]


def _not_run() -> set[str]:
    """The scripts docs/conf.py shows without running them (its NOT_RUN)."""
    tree = ast.parse((ROOT / "docs" / "conf.py").read_text("utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and getattr(node.targets[0], "id", "") == "NOT_RUN":
            return set(ast.literal_eval(node.value))
    raise AssertionError("docs/conf.py has no NOT_RUN")


def test_gallery_has_a_page_per_example(site):
    scripts = sorted(EXAMPLES.glob("[0-9]*.py"))
    assert len(scripts) >= 9
    not_run = _not_run()
    assert not_run == {"05_monte_carlo_dask.py"}
    index = parse(site / GALLERY / "index.html")
    linked = {urlsplit(v).path for _, a, v in index.urls if a == "href"}
    for script in scripts:
        assert f"{script.stem}.html" in linked, script.name
        raw = (site / GALLERY / f"{script.stem}.html").read_text("utf-8")
        page = parse(site / GALLERY / f"{script.stem}.html")
        text = "".join(page.text)
        assert f"python examples/{script.name}" in text  # its docstring
        figures = [v for t, a, v in page.urls if t == "img" and a == "src" and "sphx_glr" in v]
        printed = raw.count('class="sphx-glr-script-out')  # the blocks of what it printed
        if script.name in not_run:  # shown, not run: its code, no output
            assert figures == [] and printed == 0 and "Monte Carlo" in text
        else:  # run by the build: what it printed, and its figures
            assert printed >= 1, f"{script.name}: no output on its gallery page"
            assert figures, f"{script.name}: no figure on its gallery page"


@needs_chromium
def test_gallery_shows_figures_and_sidebar_in_chromium(site, tmp_path):
    """The gallery as a reader sees it at 1280 px: a navigation sidebar linking every section
    of the site, a thumbnail per example, and on the examples' pages their figures, loaded,
    at a readable width; every page of the executed scripts has at least one, and among them
    are the figures the issue names (speed, current, p-V, the start, a sweep)."""
    scripts = sorted(EXAMPLES.glob("[0-9]*.py"))
    pages = {"index": site / GALLERY / "index.html"}
    pages |= {s.stem: site / GALLERY / f"{s.stem}.html" for s in scripts}
    seen = _see(pages, tmp_path)
    sections = {urlsplit(p.as_uri()).path for p in _toctree_pages(site)}
    assert len(sections) >= 10
    for name, page in seen.items():
        missing = sections - _sidebar(page)
        assert not missing, f"{name}: the sidebar does not link {sorted(missing)}"
    thumbs = [i for i in seen["index"]["images"] if i["src"].endswith("_thumb.png")]
    assert len(thumbs) == len(scripts) and all(i["natural"] > 0 for i in thumbs), thumbs
    not_run = {Path(n).stem for n in _not_run()}
    figures = {name: _figures(seen[name]) for name in pages if name != "index"}
    for name, shown in figures.items():
        if name in not_run:
            assert shown == [], name
        else:
            assert shown, f"{name}: no figure loaded on its gallery page"
    alts = {i["alt"] for shown in figures.values() for i in shown}
    assert sum(len(v) for v in figures.values()) >= 5
    for alt in ("run/speed.png", "run/current.png", "pv.png", "glow_plugs/start.png",
                "sweep/sweep_speed.png"):  # fmt: skip
        assert alt in alts, f"no figure {alt} in the gallery ({sorted(alts)})"
    # the thumbnails of the executed scripts are their figures, not the stock placeholder
    placeholder = (site / "_images" / f"sphx_glr_{sorted(not_run)[0]}_thumb.png").read_bytes()
    for s in scripts:
        thumb = (site / "_images" / f"sphx_glr_{s.stem}_thumb.png").read_bytes()
        assert (thumb == placeholder) == (s.stem in not_run), s.name


@needs_chromium
def test_gallery_check_catches_missing_figures_and_sidebar(tmp_path):
    """Negative control: a page whose figure does not load, one whose figure is a thumbnail's
    size, and one whose sidebar is hidden (display: none) or too short are reported as such."""
    good = "<html><body style='margin:0'><nav style='position:fixed;left:0;top:0;width:200px;"
    good += "height:100%%'><a href='a.html'>a</a></nav>%s</body></html>"
    png = tmp_path / "fig.png"
    png.write_bytes(_png(600, 300))
    pages = {
        "ok": good % "<img class='sphx-glr-single-img' src='fig.png' style='margin-left:300px'>",
        "broken": good % "<img class='sphx-glr-single-img' src='missing.png'>",
        "small": good % "<img class='sphx-glr-single-img' src='fig.png' width='100'>",
        "hidden": "<html><body><nav style='display:none'><a href='a.html'>a</a></nav></body>",
        "short": "<html><body><nav style='height:50px'><a href='a.html'>a</a></nav></body>",
    }
    paths = {}
    for name, text in pages.items():
        paths[name] = tmp_path / f"{name}.html"
        paths[name].write_text(text)
    seen = _see(paths, tmp_path)
    a = urlsplit((tmp_path / "a.html").as_uri()).path
    assert _sidebar(seen["ok"]) == {a} and len(_figures(seen["ok"])) == 1
    assert _figures(seen["broken"]) == [] and _figures(seen["small"]) == []
    assert _sidebar(seen["hidden"]) == set() and _sidebar(seen["short"]) == set()


def _png(width: int, height: int) -> bytes:
    """A grey PNG image of ``width`` x ``height`` px."""
    import struct
    import zlib

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    rows = b"".join(b"\x00" + b"\x80" * width for _ in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(rows))
        + chunk(b"IEND", b"")
    )

"""Build the documentation site: ``python docs/build.py [OUTPUT_DIR]``.

Sphinx with warnings as errors (``-W --keep-going``: every warning is listed, then the build
fails); the HTML goes to ``OUTPUT_DIR`` (default ``docs/_build/html``), the doctrees next to
it. Needs the ``docs`` extra: ``pip install ".[docs]"``. The example gallery runs every
script of ``examples/`` but the Dask Monte Carlo (``docs/conf.py``), in this process; with the
compiled model cached that adds about half a minute to the half minute the rest takes,
and the first build after a change of the model's sources compiles it (about a minute more
on two cores). ``sphinx-build -D plot_gallery=0 ...`` builds the gallery without running the
scripts (no figures), for a quick look at the text.

A build that succeeds leaves :data:`STAMP` in its output folder: the digest of what the site
is made of (:func:`sources_digest`: ``docs/``, ``examples/``, the package's sources and data,
the README, ``pyproject.toml``, and the versions of Python and the packages that render it);
:func:`is_built` tells whether a folder holds a successful build of the sources as they are
(the test suite then reads that site instead of building its own: the CI builds it first).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import sys
from collections.abc import Iterator
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
#: the file a successful build leaves in its output folder
STAMP = ".cranksim-build.json"
#: what the site is made of (folders, searched recursively, and files), below the root
SOURCES = ("docs", "examples", "src/cranksim", "README.md", "pyproject.toml")
#: never part of the digest: what builds write, caches
SKIPPED = ("_build", "_generated", "__pycache__", ".ipynb_checkpoints")
#: the packages whose versions change the rendered site
RENDERERS = ("sphinx", "sphinx_gallery", "furo", "matplotlib", "numpy", "numba", "pydantic")


def sources_digest() -> str:
    """SHA-256 of every file the site is made of and of its renderers' versions."""
    from importlib import metadata

    digest = hashlib.sha256(sys.version.encode())
    for name in RENDERERS:
        try:
            digest.update(f"{name}={metadata.version(name)}".encode())
        except metadata.PackageNotFoundError:
            digest.update(f"{name}=none".encode())
    for entry in SOURCES:
        path = ROOT / entry
        files = [path] if path.is_file() else sorted(path.rglob("*"))
        for f in files:
            rel = f.relative_to(ROOT)
            if f.is_file() and not any(part in SKIPPED for part in rel.parts):
                digest.update(str(rel).encode())
                digest.update(f.read_bytes())
    return digest.hexdigest()


def is_built(out: Path | str = DOCS / "_build" / "html") -> bool:
    """True when ``out`` holds a successful build of the sources as they are now."""
    try:
        stamp = json.loads((Path(out) / STAMP).read_text("utf-8"))
    except (OSError, ValueError):
        return False
    return stamp.get("sources") == sources_digest() and (Path(out) / "index.html").is_file()


@contextlib.contextmanager
def _one_build_at_a_time() -> Iterator[None]:
    """Hold an exclusive lock on ``docs/_generated/.build.lock`` for the whole build: every
    build writes the generated pages and the gallery into ``docs/_generated`` (the Sphinx
    source folder, whatever the output folder), so two at once (two test workers, two
    terminals) would write the same files. Without ``fcntl`` (Windows) there is no lock."""
    try:
        import fcntl
    except ImportError:
        yield
        return
    lock = DOCS / "_generated" / ".build.lock"
    lock.parent.mkdir(exist_ok=True)
    with lock.open("a") as f:
        fcntl.flock(f, fcntl.LOCK_EX)  # waits for a build under way; released on close
        yield


def build(out: Path | str = DOCS / "_build" / "html", *, quiet: bool = False) -> int:
    """Build the site into ``out``; the exit code of sphinx-build (0: built, no warning)."""
    from sphinx.cmd.build import build_main

    out = Path(out)
    args = ["-W", "--keep-going", "-b", "html", "-d", str(out.parent / (out.name + ".doctrees"))]
    if quiet:
        args.append("-q")
    with _one_build_at_a_time():
        (out / STAMP).unlink(missing_ok=True)
        digest = sources_digest()  # before the build: an edit during it is not stamped
        code = build_main([*args, str(DOCS), str(out)])
        if code == 0:
            (out / STAMP).write_text(json.dumps({"sources": digest}), "utf-8")
        return code


if __name__ == "__main__":
    sys.exit(build(sys.argv[1] if len(sys.argv) > 1 else DOCS / "_build" / "html"))

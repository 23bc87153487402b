"""Export the cranking system as an FMI 2.0 co-simulation FMU (pythonfmu's builder).

The FMU holds the slave script (:mod:`cranksim.fmu.slave`), pythonfmu's FMI wrapper
binaries and the chosen parameter set as ``resources/cranksim_params.toml``, written with
:func:`~cranksim.params.loader.to_toml` after the overrides were applied: the FMU no longer
depends on the user's parameter file. It does depend on a Python interpreter in which
cranksim is importable (see the model description's text and :mod:`cranksim.fmu.slave`).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
import zipfile
from collections.abc import Iterable
from pathlib import Path

from cranksim.errors import CranksimError
from cranksim.io.atomic import check_output_file, file_marker, write_output_file

SLAVE_MODULE = "cranksim_fmu_slave"  # the slave script's module name inside the FMU
PARAMS_RESOURCE = "cranksim_params.toml"


def export_fmu(params_source: str, out: Path, overrides: Iterable[str] = ()) -> Path:
    """Build the FMU of ``params_source`` (built-in set name or TOML file) into ``out``.

    Parameters
    ----------
    params_source : str
        Built-in parameter set name or TOML path.
    out : Path
        The ``.fmu`` file to write (replaced atomically: built in a temporary folder next
        to it, then renamed). An existing file is replaced only when cranksim wrote it (the
        archive's comment carries :func:`~cranksim.io.atomic.file_marker`), else with
        ``--force`` (:func:`~cranksim.io.atomic.forcing`), as every single-file output.
    overrides : iterable of str
        ``section.key=value`` overrides applied before the set is embedded.

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    CranksimError
        An unknown or invalid parameter set, a set without an engine, an output path that
        is not a ``.fmu`` file, cannot be written or holds a file cranksim did not write.
    """
    from cranksim.model.operating import operating_point
    from cranksim.params.loader import load_params, to_toml

    out = Path(out)
    if out.suffix.lower() != ".fmu":
        raise CranksimError(f"--out {out}: the FMU file name must end in .fmu")
    check_output_file(out)  # before the build: a file cranksim did not write needs --force
    loaded = load_params(params_source, list(overrides))
    if loaded.params.engine is None or loaded.params.oil is None:
        raise CranksimError(
            f"{loaded.origin} has no [engine]/[oil] section: an FMU needs the complete "
            "cranking system"
        )
    operating_point(loaded)  # the temperature laws at the set's own conditions
    try:
        from pythonfmu.builder import FmuBuilder
    except ImportError as exc:  # pragma: no cover - a dependency of cranksim
        raise CranksimError(f"FMU export needs the pythonfmu package ({exc})") from None
    if not FmuBuilder.has_binary():
        raise CranksimError("pythonfmu has no FMI wrapper binary for this platform")

    try:
        with tempfile.TemporaryDirectory(prefix="cranksim-fmu-") as tmp:
            work = Path(tmp)
            src = work / "src"
            src.mkdir()
            script = src / f"{SLAVE_MODULE}.py"
            shutil.copyfile(Path(__file__).with_name("slave.py"), script)
            params_file = src / PARAMS_RESOURCE
            params_file.write_text(to_toml(loaded), encoding="utf-8")
            built = _build(script, work / "build" / out.name, [params_file])
            with zipfile.ZipFile(built, "a") as archive:  # the archive comment says who wrote it
                archive.comment = file_marker("fmu").encode()
            write_output_file(out, built.read_bytes())
    except OSError as exc:
        raise CranksimError(f"cannot write {out}: {exc.strerror or exc}") from None
    return out


def _build(script: Path, dest: Path, project_files: list[Path]) -> Path:
    """Run pythonfmu's builder, leaving ``sys.path`` and ``sys.modules`` as they were.

    The builder imports the script as a top-level module from its folder (and puts that
    folder on ``sys.path``); both are undone so that a later FMU instance in this process
    imports its own copy from its resources.
    """
    from pythonfmu.builder import FmuBuilder

    saved_path = list(sys.path)
    before = set(sys.modules)
    dest.parent.mkdir(parents=True, exist_ok=True)
    try:
        return Path(
            FmuBuilder.build_FMU(
                script,
                dest=dest,
                project_files=project_files,
                needsExecutionTool="true",
                canHandleVariableCommunicationStepSize="true",
            )
        )
    finally:
        sys.path[:] = saved_path
        for name in set(sys.modules) - before:
            if name == SLAVE_MODULE or name.startswith(SLAVE_MODULE + "."):
                del sys.modules[name]

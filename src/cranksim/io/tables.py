"""Tables on disk: a trace or a study's results as CSV (the default) or Parquet.

One writer and one reader for both formats, so every command writes the same way:

- **CSV** as cranksim always wrote it (a header of display names, ``%.8g`` for traces).
- **Parquet** (`Apache Parquet <https://parquet.apache.org/docs/file-format/>`_, through
  pyarrow): float64 columns stored exactly (a float64 round trip), zstd-compressed with the
  BYTE_STREAM_SPLIT encoding (the bytes of the floats grouped by significance, which
  compresses smooth signals better). Each column's schema field carries the unit and
  description the caller gives (``columns``: ``unit``, ``description`` and, for trace
  signals, ``si_unit``, ``si_name``, ``si_factor``: display value = SI value x factor;
  :func:`cranksim.results.columns.describe_columns` gives them from the glossary, the
  parameter schema and the metrics' names: io itself knows no units); the file's metadata
  carries ``cranksim`` (a JSON document: version, kind, and the run's summary when it is
  small).

Files are written atomically (:func:`cranksim.io.atomic.write_file_atomically`);
:func:`table_bytes` gives the bytes for a writer that is already inside a temporary folder
(:func:`cranksim.io.run.write_result`).
"""

from __future__ import annotations

import io
import json
import math
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from cranksim.errors import CranksimError
from cranksim.io.atomic import write_file_atomically
from cranksim.io.files import MAX_MEASUREMENT_BYTES, decode_text, read_bytes

FORMATS = ("csv", "parquet")
SUFFIXES = {"csv": ".csv", "parquet": ".parquet"}
#: zstd level: 12 compresses a 20 s trace 10 % better than the default 3 (1.54 against
#: 1.71 MB), in about 0.1 s; 19 gains 1 % more at ten times the time. Reading is as fast at
#: any level
COMPRESSION, COMPRESSION_LEVEL = "zstd", 12
METADATA_KEY = b"cranksim"  # the file metadata entry: a JSON document
MAX_SUMMARY_BYTES = 65536  # a summary larger than this as JSON stays out of the file metadata

#: What a writer knows of the columns: name -> {"unit": ..., "description": ..., ...}, or a
#: function of the name giving that (e.g. :func:`cranksim.results.columns.column_info`)
Columns = Mapping[str, Mapping[str, str]] | Callable[[str], Mapping[str, str]]


def _info(columns: Columns | None, name: str) -> Mapping[str, str]:
    if columns is None:
        return {}
    if callable(columns):
        return columns(name) or {}
    return columns.get(name) or {}


# ---------------------------------------------------------------- formats and names
def check_format(fmt: str) -> str:
    """``fmt`` in lower case if it is one of :data:`FORMATS`, else a CranksimError."""
    f = str(fmt).lower()
    if f not in FORMATS:
        raise CranksimError(f"unknown table format '{fmt}' (choose {' or '.join(FORMATS)})")
    return f


def table_name(stem: str, fmt: str) -> str:
    """The file name of table ``stem`` in format ``fmt``: ``table_name("trace", "parquet")``
    is ``trace.parquet``."""
    return stem + SUFFIXES[check_format(fmt)]


def format_of(path: str | Path) -> str:
    """The format of a table file, from its suffix (.csv or .parquet)."""
    suffix = Path(path).suffix.lower()
    for fmt, s in SUFFIXES.items():
        if suffix == s:
            return fmt
    raise CranksimError(f"{path}: not a table file (the name must end in .csv or .parquet)")


# ---------------------------------------------------------------- writing
def table_bytes(
    data: Mapping[str, Any] | Any,
    fmt: str,
    *,
    metadata: Mapping[str, Any] | None = None,
    columns: Columns | None = None,
    float_format: str | None = None,
    significant_digits: int | None = None,
) -> bytes:
    """A table as the bytes of a CSV or Parquet file.

    Parameters
    ----------
    data : mapping of column name to 1-D array, or pandas.DataFrame
        The columns (a trace's :meth:`~cranksim.results.result.Result.display_table`, or a
        study's table).
    fmt : {"csv", "parquet"}
        The file format.
    metadata : mapping, optional
        JSON-able document stored in the Parquet file's metadata under ``cranksim``
        (ignored for CSV). A ``summary`` entry is left out when its JSON exceeds
        :data:`MAX_SUMMARY_BYTES`.
    columns : mapping or callable, optional
        Parquet only: each column's ``unit``, ``description``... (strings), stored in its
        schema field (see :data:`Columns`; e.g.
        :func:`cranksim.results.columns.describe_columns` of the names).
    float_format : str, optional
        printf format of floats in CSV: for a mapping ``%.8g`` by default (as
        ``numpy.savetxt`` writes), for a DataFrame pandas' shortest round trip by default.
    significant_digits : int, optional
        Parquet only: store each float rounded to this many significant decimal digits
        (the value a CSV written with ``%.{N}g`` reads back as, exactly) instead of the
        exact float64; smaller files (see Notes). Recorded in the file metadata.

    Returns
    -------
    bytes

    Notes
    -----
    Sizes measured for the default 20 s run of ``ned-r78m45`` (cranksim 0.3: 20001 rows, 23
    columns): CSV (``%.8g``) 3.98 MB; Parquet with exact float64 1.54 MB (2.6x smaller: the
    low bytes of a computed float64 are incompressible); Parquet at 8 significant digits
    1.25 MB (3.2x smaller), with the CSV's values exactly. With today's trace (more
    columns: film temperature, thermal and start states) the ratio is about 2.3x at either
    precision (4.18 MB CSV, 1.82 MB Parquet at 8 digits); ``tests/io/test_tables.py`` holds
    the accepted floor (issue 23: 2.2x).

    Examples
    --------
    >>> data = {"time_s": [0.0, 0.001], "current_A": [1.0 / 3.0, 2.0]}
    >>> table_bytes(data, "csv").decode().splitlines()
    ['time_s,current_A', '0,0.33333333', '0.001,2']
    >>> table_bytes(data, "parquet")[:4]
    b'PAR1'
    """
    fmt = check_format(fmt)
    if fmt == "csv":
        return _csv_bytes(data, float_format)
    if significant_digits is not None:
        n = int(significant_digits)
        if not 1 <= n <= 17:
            raise CranksimError(f"significant_digits {significant_digits!r}: give 1..17")
        data = _rounded(data, n)
        metadata = {**(metadata or {}), "significant_digits": n}
    return _parquet_bytes(data, metadata, columns)


def _rounded(data: Any, digits: int) -> Any:
    """The float columns of ``data`` rounded to ``digits`` significant decimal digits, as
    ``float("%.{digits}g" % x)`` (correctly rounded both ways: what such a CSV reads as)."""

    def r(x: Any) -> np.ndarray:
        return np.char.mod(f"%.{digits}g", np.asarray(x, dtype=np.float64)).astype(np.float64)

    if isinstance(data, Mapping):
        return {k: r(v) for k, v in data.items()}
    out = data.copy()
    for c in out.columns:
        if out[c].dtype.kind == "f":
            out[c] = r(out[c].to_numpy())
    return out


def write_table(
    path: str | Path,
    data: Mapping[str, Any] | Any,
    *,
    metadata: Mapping[str, Any] | None = None,
    columns: Columns | None = None,
    float_format: str | None = None,
    significant_digits: int | None = None,
) -> Path:
    """Write a table atomically as CSV or Parquet (by the suffix of ``path``).

    See :func:`table_bytes` for the arguments; returns ``path``.
    """
    data_bytes = table_bytes(
        data,
        format_of(path),
        metadata=metadata,
        columns=columns,
        float_format=float_format,
        significant_digits=significant_digits,
    )
    return write_file_atomically(path, data_bytes)


def write_study_table(
    folder: str | Path,
    stem: str,
    df: Any,
    fmt: str,
    *,
    metadata: Mapping[str, Any] | None = None,
    columns: Columns | None = None,
    float_format: str | None = None,
) -> Path:
    """Write ``folder/stem.csv`` or ``stem.parquet`` atomically and remove the table of the
    other format that an earlier study left in the folder (a study folder never holds two
    tables of different runs)."""
    folder = Path(folder)
    path = write_table(
        folder / table_name(stem, fmt),
        df,
        metadata=metadata,
        columns=columns,
        float_format=float_format,
    )
    for other in FORMATS:
        if other != check_format(fmt):
            (folder / table_name(stem, other)).unlink(missing_ok=True)
    return path


def _csv_bytes(data: Any, float_format: str | None) -> bytes:
    if isinstance(data, Mapping):
        header = ",".join(data)
        columns = np.column_stack([np.asarray(v, dtype=float) for v in data.values()])
        buf = io.StringIO()
        np.savetxt(
            buf,
            columns,
            delimiter=",",
            header=header,
            comments="",
            fmt=float_format or "%.8g",
        )
        return buf.getvalue().encode()
    return data.to_csv(index=False, float_format=float_format).encode()


def _arrow_table(data: Any):
    import pyarrow as pa

    if isinstance(data, Mapping):
        names = list(data)
        arrays = [pa.array(np.asarray(v, dtype=np.float64)) for v in data.values()]
        return pa.Table.from_arrays(arrays, names=names)
    try:
        return pa.Table.from_pandas(data, preserve_index=False)
    except (pa.ArrowInvalid, pa.ArrowTypeError):
        # a column of mixed types (a varied parameter given as numbers and words): as text,
        # the way the CSV writes it
        fixed = data.copy()
        for c in fixed.columns:
            try:
                pa.array(fixed[c], from_pandas=True)
            except (pa.ArrowInvalid, pa.ArrowTypeError):
                fixed[c] = [None if v is None else str(v) for v in fixed[c]]
        return pa.Table.from_pandas(fixed, preserve_index=False)


def _file_metadata(metadata: Mapping[str, Any] | None) -> bytes:
    from cranksim import __version__

    doc = {"cranksim_version": __version__, **(metadata or {})}
    if "summary" in doc:
        text = json.dumps(doc["summary"], default=_jsonable, allow_nan=False)
        if len(text.encode()) > MAX_SUMMARY_BYTES:
            del doc["summary"]
    return json.dumps(doc, default=_jsonable, allow_nan=False).encode()


def _parquet_bytes(data: Any, metadata: Mapping[str, Any] | None, columns: Columns | None) -> bytes:
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = _arrow_table(data)
    fields = []
    for f in table.schema:
        info = {str(k): str(v) for k, v in _info(columns, f.name).items()}
        fields.append(f.with_metadata(info) if info else f)
    file_meta = dict(table.schema.metadata or {})
    file_meta[METADATA_KEY] = _file_metadata(metadata)
    table = pa.Table.from_arrays(table.columns, schema=pa.schema(fields, metadata=file_meta))
    floats = [f.name for f in table.schema if pa.types.is_floating(f.type)]
    others = [f.name for f in table.schema if f.name not in floats]
    buf = io.BytesIO()
    pq.write_table(
        table,
        buf,
        compression=COMPRESSION,
        compression_level=COMPRESSION_LEVEL,
        # floats: no dictionary (their values hardly repeat) but split bytes; the rest
        # (status, error, keys, integers) dictionary-encoded
        use_dictionary=others or False,
        use_byte_stream_split=floats or False,
    )
    return buf.getvalue()


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, np.generic):
        obj = obj.item()
    elif isinstance(obj, np.ndarray):
        return [_jsonable(v) for v in obj.tolist()]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, (int, float, str, bool)) or obj is None:
        return obj
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


# ---------------------------------------------------------------- reading
def read_table(path: str | Path):
    """A table file (CSV or Parquet, by its suffix) as a pandas DataFrame.

    Parquet columns come back with the types and the float64 values they were written
    with. CSV is read with pandas' defaults except that an empty field stays an empty
    string in text columns (as the studies write ``error``); an empty field in a number
    column is NaN.
    """
    import pandas as pd

    path = Path(path)
    if format_of(path) == "csv":
        text = decode_text(read_bytes(path, "table", MAX_MEASUREMENT_BYTES), str(path))
        try:
            df = pd.read_csv(io.StringIO(text))
        except (ValueError, pd.errors.ParserError) as exc:  # EmptyDataError is a ValueError
            raise CranksimError(f"{path}: not a readable CSV table ({exc})") from None
        for c in df.columns:
            if df[c].dtype.kind not in "biufcmM":  # text: an empty field is ""
                df[c] = df[c].fillna("")
        return df
    import pyarrow.parquet as pq

    try:
        return pq.read_table(path).to_pandas()
    except OSError as exc:
        raise CranksimError(f"cannot read {path}: {exc}") from None


def read_table_metadata(path: str | Path) -> tuple[dict[str, dict[str, str]], dict[str, Any]]:
    """(column metadata, cranksim metadata) of a Parquet table written by :func:`write_table`.

    The first maps each column to its ``unit``, ``description`` ... (what the writer was
    given as ``columns``); the second is the file's ``cranksim`` document (version, kind,
    the run's summary when it was small).
    """
    import pyarrow.parquet as pq

    if format_of(path) != "parquet":
        raise CranksimError(f"{path}: only a Parquet table carries metadata")
    try:
        schema = pq.read_schema(path)
    except OSError as exc:
        raise CranksimError(f"cannot read {path}: {exc}") from None
    columns = {
        f.name: {k.decode(): v.decode() for k, v in (f.metadata or {}).items()} for f in schema
    }
    raw = (schema.metadata or {}).get(METADATA_KEY)
    return columns, (json.loads(raw) if raw else {})

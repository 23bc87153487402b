"""One loading path for every file cranksim reads (parameter sets, spread files, measurements).

Before anything is parsed, :func:`read_bytes` checks that the path is a regular file (a FIFO,
a character device such as ``/dev/zero`` or a folder is refused: the first would hang, the
second never ends) and that it is not larger than the limit of its kind; it then reads at
most that many bytes, so a file that grows while it is read cannot exhaust the memory.
:func:`decode_text` turns the bytes into text: UTF-8 with or without a byte-order mark;
UTF-16, binary data and other encodings (Latin-1) are refused with a message that says what
the file looks like and how to save it. :func:`load_toml` adds the TOML parser and turns its
failures (malformed text, nesting deeper than Python's recursion limit, integers of
thousands of digits) into one :class:`~cranksim.errors.CranksimError` naming the file.

Every error raised here is of the class the caller names (``ParameterError`` for parameter
and spread files, ``MeasurementError`` for measurements) and names the file.
"""

from __future__ import annotations

import os
import re
import stat
import sys
import tomllib
from pathlib import Path
from typing import Any

from cranksim.errors import CranksimError

__all__ = [
    "MAX_MEASUREMENT_BYTES",
    "MAX_NESTING",
    "MAX_TOML_BYTES",
    "decode_text",
    "load_toml",
    "nesting_depth",
    "read_bytes",
]

MAX_TOML_BYTES = 4 * 1024**2  # a parameter set is about 10 kB, a spread file 1 kB
MAX_MEASUREMENT_BYTES = 1024**3  # 1 GiB: a 1,000,000-row, 6-column CSV is about 60 MB
MAX_NESTING = 8  # deepest table/array nesting any cranksim TOML file needs is 3
_CHUNK = 1024**2

_BOMS = (
    (b"\xff\xfe\x00\x00", "UTF-32 (little endian)"),
    (b"\x00\x00\xfe\xff", "UTF-32 (big endian)"),
    (b"\xff\xfe", "UTF-16 (little endian)"),
    (b"\xfe\xff", "UTF-16 (big endian)"),
)
UTF8_BOM = b"\xef\xbb\xbf"


def _human(n: float) -> str:
    for unit in ("bytes", "kB", "MB", "GB", "TB"):
        if n < 1024 or unit == "TB":
            return f"{n:.0f} {unit}" if unit == "bytes" else f"{n:.1f} {unit}"
        n /= 1024
    return f"{n:.1f} TB"  # pragma: no cover


def read_bytes(
    path: str | Path,
    what: str,
    limit: int,
    error: type[CranksimError] = CranksimError,
) -> bytes | bytearray:
    """The bytes of the regular file ``path``, at most ``limit`` of them (a ``bytearray``
    from 1 MB on: no second copy).

    Parameters
    ----------
    path : str or Path
        The file.
    what : str
        What the file is, for the messages (``"parameter file"``).
    limit : int
        Largest size accepted [bytes].
    error : type
        The :class:`CranksimError` subclass raised.

    Raises
    ------
    CranksimError
        (of class ``error``) naming the file when it does not exist, is not a regular file
        (folder, FIFO, device, socket), cannot be read, or is larger than ``limit``.
    """
    path = Path(path)
    try:
        # O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except FileNotFoundError:
        raise error(f"{path}: no such file ({what})") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what}") from None
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror or exc})") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = (
                "a folder"
                if stat.S_ISDIR(st.st_mode)
                else "a FIFO (named pipe)"
                if stat.S_ISFIFO(st.st_mode)
                else "a device"
                if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
                else "a socket"
                if stat.S_ISSOCK(st.st_mode)
                else "not a regular file"
            )
            raise error(f"{path}: is {kind}; a {what} must be a regular file")
        if st.st_size > limit:
            raise error(f"{path}: {_human(st.st_size)}; a {what} may be at most {_human(limit)}")
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        # one buffer of the announced size (chunks joined at the end would hold the file
        # twice); a file that grows while it is read may reach the limit, no more
        buf = bytearray(min(st.st_size, limit) + 1)
        total = 0
        with open(fd, "rb", buffering=0, closefd=False) as reader:
            while True:
                if total == len(buf):
                    if total > limit:  # it grew while being read
                        raise error(
                            f"{path}: more than {_human(limit)}; a {what} may be at most that"
                        )
                    buf.extend(bytes(min(_CHUNK, limit + 1 - total)))
                with memoryview(buf) as view:
                    got = reader.readinto(view[total:])
                if not got:
                    break
                total += got
        del buf[total:]
        return bytes(buf) if total < _CHUNK else buf  # a large file: no copy (bytes-like)
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror or exc})") from None
    finally:
        os.close(fd)


def decode_text(
    data: bytes,
    origin: str,
    error: type[CranksimError] = CranksimError,
    *,
    allow_utf16: bool = False,
    allow_latin1: bool = False,
) -> str:
    """Text of ``data``: UTF-8, an optional UTF-8 byte-order mark removed.

    ``allow_utf16`` also accepts UTF-16/32 with a byte-order mark (what Excel writes as
    "Unicode text"); ``allow_latin1`` falls back to Latin-1 for bytes that are not UTF-8
    (measurement loggers). Binary data (NUL bytes) is always refused.

    Examples
    --------
    >>> decode_text(b"\\xef\\xbb\\xbfbore = 0.081", "p.toml")
    'bore = 0.081'
    """
    if data.startswith(UTF8_BOM):
        data = data[len(UTF8_BOM) :]
    else:
        for bom, name in _BOMS:
            if data.startswith(bom):
                if allow_utf16:
                    codec = "utf-32" if "32" in name else "utf-16"
                    try:
                        return data.decode(codec)
                    except UnicodeDecodeError as exc:
                        raise error(f"{origin}: not valid {name} text ({exc.reason})") from None
                raise error(
                    f"{origin}: the file is {name} text; cranksim reads UTF-8: save it as "
                    "UTF-8 (e.g. iconv -f UTF-16 -t UTF-8, or 'UTF-8' in the editor's "
                    "Save As dialog)"
                )
    nul = data.find(b"\x00")
    if nul >= 0:
        raise error(
            f"{origin}: binary data (a NUL byte at byte {nul}): not a text file; "
            "expected UTF-8 text"
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        if allow_latin1:
            return data.decode("latin-1")
        line = data.count(b"\n", 0, exc.start) + 1
        raise error(
            f"{origin}: not UTF-8 text (byte 0x{data[exc.start]:02x} in line {line}; "
            "Latin-1 or Windows-1252?); save the file as UTF-8"
        ) from None


def nesting_depth(value: Any) -> int:
    """Depth of nested tables/arrays in a parsed TOML value (a scalar has depth 0).

    Examples
    --------
    >>> nesting_depth({"a": {"b": [1, [2]]}})
    4
    """
    depth = 0
    stack = [(value, 0)]
    while stack:
        v, d = stack.pop()
        if isinstance(v, dict):
            stack.extend((x, d + 1) for x in v.values())
            depth = max(depth, d + 1)
        elif isinstance(v, list):
            stack.extend((x, d + 1) for x in v)
            depth = max(depth, d + 1)
    return depth


_TABLE = re.compile(r"^\s*\[\[?\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r"^\s*([A-Za-z0-9_.\"' -]+?)\s*=")
_DIGITS = re.compile(r"\d[\d_]*")


def _long_number_at(text: str) -> str | None:
    """Where the first integer too long for Python to convert stands in the TOML ``text``:
    ``"line N, <table>.<key>: a D-digit number"``, or None when no line holds one (the
    line's key and the table header above it, read by pattern: the document did not
    parse)."""
    limit = sys.get_int_max_str_digits() or 4300
    table = ""
    for number, line in enumerate(text.splitlines(), start=1):
        header = _TABLE.match(line)
        if header:
            table = header.group(1).strip()
            continue
        runs = [m.group(0).replace("_", "") for m in _DIGITS.finditer(line)]
        longest = max((len(r) for r in runs), default=0)
        if longest > limit:
            key = _KEY.match(line)
            name = key.group(1).strip().strip("\"'") if key else "a value"
            field = f"{table}.{name}" if table and key else name
            return f"line {number}, {field}: a {longest}-digit number"
    return None


def load_toml(
    path: str | Path,
    what: str,
    error: type[CranksimError] = CranksimError,
    *,
    origin: str | None = None,
    text: str | None = None,
    limit: int = MAX_TOML_BYTES,
) -> dict[str, Any]:
    """Read, decode and parse a TOML file (or ``text`` already read, named ``origin``).

    Raises ``error`` naming the file for every failure: see :func:`read_bytes` and
    :func:`decode_text`; malformed TOML (with its line and column); nesting deeper than
    :data:`MAX_NESTING`; an integer too long to convert (Python refuses more than 4300
    digits).
    """
    origin = str(path) if origin is None else origin
    if text is None:
        text = decode_text(read_bytes(path, what, limit, error), origin, error)
    elif text.startswith("\ufeff"):
        text = text[1:]
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{origin}: malformed TOML: {exc}") from None
    except RecursionError:
        raise error(
            f"{origin}: arrays or inline tables nested too deeply; a {what} nests at most "
            f"{MAX_NESTING} levels"
        ) from None
    except ValueError as exc:  # "Exceeds the limit (4300 digits) for integer string ..."
        where = _long_number_at(text)
        raise error(
            f"{origin}: {where or f'a number cranksim cannot read ({exc})'}; integers "
            f"of at most {sys.get_int_max_str_digits() or 4300} digits are read, and every "
            "value is a plain number of at most a few dozen digits"
        ) from None
    depth = nesting_depth(doc)
    if depth > MAX_NESTING:
        raise error(
            f"{origin}: arrays or tables nested {depth} levels deep; a {what} nests at most "
            f"{MAX_NESTING} levels"
        )
    return doc

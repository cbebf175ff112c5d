"""The one reader of numeric table files (CSV) that a case or a command names.

Every input table goes through here — the rod velocity of ``motion.file``, the PSD of
``rod.psd_file``, the line scan of ``rod.profile_file``, the test data and DMA master curves of
``sealehl material fit`` / ``fit-prony`` — so each gets the same checks and one
:class:`~sealehl.errors.CaseError` that names the field (or the command argument), the file and
the line:

- the file name: no NUL byte; a regular file, at most :data:`MAX_BYTES` long;
- the encoding: UTF-8 (a UTF-8 byte-order mark is accepted and dropped); UTF-16/UTF-32 text,
  Latin-1 or other legacy encodings, NUL bytes and other binary content are refused with a
  message saying to save the file as UTF-8 text;
- the layout: cells separated by commas, semicolons or tabs (or else by spaces), ``#`` starts
  a comment, blank lines are skipped, one header line (optional or required);
- the cells: numbers (``float`` syntax); text, NaN and inf (also from overflow, ``1e999``)
  are refused with the line and column;
- the size: at least the needed columns on every data row and at least ``min_rows`` rows;
- optionally: positive columns, and a column that must increase strictly with consecutive
  values at least :data:`RESOLUTION` of the column's span apart (times 1e-15 s apart in a 1 s
  table cannot be stepped between).

:func:`read_text` (the decoding checks alone) and :func:`read_rows` (a :class:`Table` of text
cells, for tables with a text column or header units) are the building blocks of
:func:`read_table`.
"""

from __future__ import annotations

import codecs
import math
import re
import stat
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import CaseError, close_match_hint

__all__ = ["MAX_BYTES", "RESOLUTION", "Table", "check_file_name", "read_rows", "read_table",
           "read_text"]

#: Largest table file read [bytes] (a 10-million-point line scan is about 400 MB of text).
MAX_BYTES = 512 * 2**20

#: Smallest spacing of an increasing column, relative to its span (first to last value).
RESOLUTION = 1e-9

_SEPARATORS = re.compile(r"[,;\t]")
#: Control characters that never occur in a text table (tab, LF and CR are fine).
_BINARY = re.compile(r"[\x00-\x08\x0b\x0c\x0e-\x1f\x7f]")
_WORDS = {1: "one", 2: "two", 3: "three", 4: "four"}


def _count(n: int) -> str:
    return _WORDS.get(n, str(n))


def check_file_name(name: str | Path, field: str) -> None:
    """CaseError when a file name cannot name a file (a NUL byte: ``embedded null byte``)."""
    if "\x00" in str(name):
        raise CaseError(f"{field} = {str(name)!r}: a file name cannot contain a NUL byte")


def read_text(path: str | Path, field: str) -> str:
    """The text of a UTF-8 table file, or a CaseError naming ``field`` and the file.

    Refused: a NUL in the name, a missing or unreadable file, not a regular file, more than
    :data:`MAX_BYTES`, UTF-16/UTF-32 text, bytes that are not UTF-8 (Latin-1, ...), NUL bytes
    and control characters (binary content). A UTF-8 byte-order mark is dropped.
    """
    check_file_name(path, field)
    p = Path(path)
    label = f"{field} = {str(path)!r}"
    try:
        st = p.stat()
    except OSError as exc:
        raise CaseError(f"{label}: cannot be read ({exc.strerror or exc})") from None
    if not stat.S_ISREG(st.st_mode):
        raise CaseError(f"{label}: not a regular file")
    if st.st_size > MAX_BYTES:
        raise CaseError(f"{label}: {st.st_size} bytes; a table file may have at most "
                        f"{MAX_BYTES} bytes")
    try:
        raw = p.read_bytes()
    except OSError as exc:
        raise CaseError(f"{label}: cannot be read ({exc.strerror or exc})") from None
    return _decode(raw, label)


def _decode(raw: bytes, label: str) -> str:
    save = "save it as UTF-8 text"
    for bom, name in ((codecs.BOM_UTF32_LE, "UTF-32"), (codecs.BOM_UTF32_BE, "UTF-32"),
                      (codecs.BOM_UTF16_LE, "UTF-16"), (codecs.BOM_UTF16_BE, "UTF-16")):
        if raw.startswith(bom):
            raise CaseError(f"{label}: the file is {name} text; only UTF-8 is read: {save}")
    raw = raw.removeprefix(codecs.BOM_UTF8)
    nul = raw.find(b"\x00")
    if nul >= 0:
        line = raw.count(b"\n", 0, nul) + 1
        raise CaseError(f"{label}: a NUL byte on line {line} (binary data, or UTF-16 text "
                        f"without a byte-order mark); expected a UTF-8 text table: {save}")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise CaseError(
            f"{label}: not UTF-8 text (byte 0x{raw[exc.start]:02x} on line {line}; Latin-1 or "
            f"another legacy encoding, or binary data): {save}"
        ) from None
    bad = _BINARY.search(text)
    if bad is not None:
        line = text.count("\n", 0, bad.start()) + 1
        raise CaseError(f"{label}: binary content (control character U+{ord(bad.group()):04X} "
                        f"on line {line}); expected a text table")
    return text


def _cells(body: str) -> list[str]:
    if _SEPARATORS.search(body):
        return [c.strip().strip('"').strip() for c in _SEPARATORS.split(body)]
    return body.split()


def _to_float(cell: str) -> float:
    """``float(cell)``, but without Python's digit separators (``1_0`` is not 10 in a table)."""
    if "_" in cell:
        raise ValueError(cell)
    return float(cell)


def _is_number(cell: str) -> bool:
    try:
        _to_float(cell)
    except ValueError:
        return False
    return True


@dataclass(frozen=True)
class Table:
    """The text cells of a table file: ``rows`` are (line number, cells) after the header."""

    path: Path
    field: str
    header: tuple[str, ...] | None
    header_line: int
    rows: tuple[tuple[int, tuple[str, ...]], ...]

    def where(self, lineno: int) -> str:
        """``"field: name line n"``: the prefix of every message about one line."""
        return f"{self.field}: {self.path.name} line {lineno}"

    @property
    def lines(self) -> np.ndarray:
        """Line numbers of the data rows."""
        return np.array([n for n, _ in self.rows], dtype=int)

    def column(self, name: str) -> int:
        """Index of a header column, or a CaseError listing the columns."""
        if self.header is None or name not in self.header:
            got = ",".join(self.header or ())
            raise CaseError(
                f"{self.where(self.header_line)}: missing column {name}."
                f"{close_match_hint(name, self.header or ())} Got columns: {got}"
            )
        return self.header.index(name)

    def text(self, column: int | str) -> list[str]:
        """The cells of one column, as text."""
        k = self.column(column) if isinstance(column, str) else column
        return [cells[k] for _, cells in self.rows]

    def numbers(self, columns: Sequence[int | str], positive: Sequence[int | str] = ()
                ) -> np.ndarray:
        """Float array (rows, len(columns)) of the given columns (indices or header names);
        every cell a finite number, the ``positive`` ones > 0."""
        idx = [self.column(c) if isinstance(c, str) else c for c in columns]
        pos = {self.column(c) if isinstance(c, str) else c for c in positive}
        out = np.empty((len(self.rows), len(idx)))
        for i, (lineno, cells) in enumerate(self.rows):
            for j, k in enumerate(idx):
                out[i, j] = self._number(lineno, k, cells[k], k in pos)
        return out

    def _name(self, k: int) -> str:
        """The header's name of column k (0-based), or its number where the header has none
        (no header, or a header row shorter than the data rows)."""
        if self.header is not None and k < len(self.header) and self.header[k]:
            return repr(self.header[k])
        return str(k + 1)

    def _number(self, lineno: int, k: int, cell: str, positive: bool) -> float:
        where = f"{self.where(lineno)}, column {self._name(k)}"
        try:
            v = _to_float(cell)
        except ValueError:
            raise CaseError(f"{where}: {cell!r} is not a number") from None
        if not math.isfinite(v):
            raise CaseError(f"{where}: {cell!r}; expected a finite number")
        if positive and not v > 0.0:
            raise CaseError(f"{where}: {cell!r}; expected a positive number")
        return v


def read_rows(path: str | Path, field: str, *, columns: int | Sequence[str] = 2,
              header: str = "optional") -> Table:
    """Read a table file into a :class:`Table` of text cells (checks: see the module doc).

    ``columns``: the number of leading columns needed on every row (a header is optional
    or absent), or the header names that must be present (``header="required"``; every row
    then has as many cells as the header). ``header``: "optional" (one line whose cells are
    not all numbers, before the data), "required" (the first line) or "none".
    """
    if header not in ("optional", "required", "none"):
        raise ValueError(f"header = {header!r}: allowed 'optional', 'required', 'none'")
    text = read_text(path, field)
    p = Path(path)
    names = None if isinstance(columns, int) else tuple(columns)
    need = columns if isinstance(columns, int) else len(names)
    head: tuple[str, ...] | None = None
    head_line = 0
    rows: list[tuple[int, tuple[str, ...]]] = []
    for lineno, line in enumerate(text.split("\n"), 1):
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        cells = tuple(_cells(body))
        where = f"{field}: {p.name} line {lineno}"
        if not rows and head is None and header != "none" and (
                header == "required" or not all(_is_number(c) for c in cells[:need])):
            head, head_line = cells, lineno
            continue
        if names is not None:
            if len(cells) != len(head):
                raise CaseError(f"{where}: {len(cells)} values, expected {len(head)} "
                                f"({','.join(head)})")
        elif len(cells) < need:
            raise CaseError(f"{where}: expected {_count(need)} columns, got {len(cells)}: "
                            f"{body!r}")
        if names is None and not all(_is_number(c) for c in cells[:need]):
            more = " (only one header line is allowed)" if not rows else ""
            raise CaseError(f"{where}: not numbers: {body!r}{more}")
        rows.append((lineno, cells))
    table = Table(p, field, head, head_line, tuple(rows))
    if names is not None:
        if head is None:
            raise CaseError(f"{field} = {str(path)!r}: empty; expected a header "
                            f"{','.join(names)}")
        missing = [c for c in names if c not in head]
        if missing:
            hint = close_match_hint(missing[0], head)
            raise CaseError(
                f"{table.where(head_line)}: missing column(s) {', '.join(missing)}.{hint} "
                f"Expected columns: {','.join(names)}; got {','.join(head)}"
            )
    return table


def _too_few(table: Table, min_rows: int) -> CaseError:
    n = len(table.rows)
    if n == 0:
        after = " after the header" if table.header is not None else ""
        return CaseError(f"{table.field}: {table.path.name} has no data rows{after}; need at "
                         f"least {min_rows}")
    return CaseError(f"{table.field}: {table.path.name} has {n} data rows; need at least "
                     f"{min_rows}")


def check_increasing(table: Table, values: np.ndarray, label: str,
                     resolution: float = RESOLUTION) -> None:
    """CaseError unless ``values`` (one per row) increase strictly, each step at least
    ``resolution`` of the span."""
    lines = table.lines
    for i in range(1, values.size):
        if not values[i] > values[i - 1]:
            raise CaseError(f"{table.where(lines[i])}: {label} must increase strictly, got "
                            f"{float(values[i - 1])!r} then {float(values[i])!r}")
    span = float(values[-1] - values[0]) if values.size else 0.0
    if values.size >= 2:
        if not math.isfinite(span):
            raise CaseError(f"{table.field}: {table.path.name}: {label} span {float(values[0])!r} .. "
                            f"{float(values[-1])!r} overflows")
        step = np.diff(values)
        k = int(np.argmin(step))
        if step[k] < resolution * span:
            raise CaseError(
                f"{table.where(lines[k + 1])}: {label} {float(values[k])!r} and {float(values[k + 1])!r} are "
                f"{step[k]:.3g} apart, closer than the resolvable spacing {resolution:g} of the "
                f"span ({resolution * span:.3g}); merge or drop the row"
            )


def read_table(path: str | Path, field: str, columns: int | Sequence[str] = 2,
               min_rows: int = 2, *, header: str = "optional",
               positive: Sequence[int | str] = (), increasing: int | str | None = None,
               increasing_label: str | None = None) -> np.ndarray:
    """Read a numeric table file: a float array (rows, columns), every cell finite.

    Parameters
    ----------
    path, field
        The file, and the case field or command argument that named it (for the messages).
    columns
        The number of leading columns to read (more on a row are ignored), or the header
        names to read (``header="required"`` is implied).
    min_rows
        Fewest data rows.
    header
        "optional", "required" or "none" (see :func:`read_rows`).
    positive
        Columns (indices into the file, or names) that must be > 0.
    increasing
        A column (index or name) that must increase strictly, with a resolvable spacing
        (:func:`check_increasing`); ``increasing_label`` names it in the message.
    """
    if not isinstance(columns, int):
        header = "required"
    table = read_rows(path, field, columns=columns, header=header)
    if len(table.rows) < min_rows:
        raise _too_few(table, min_rows)
    cols = list(range(columns)) if isinstance(columns, int) else list(columns)
    data = table.numbers(cols, positive=positive)
    if increasing is not None:
        j = cols.index(increasing)
        label = increasing_label or (str(increasing) if isinstance(increasing, str)
                                     else f"column {increasing + 1}")
        check_increasing(table, data[:, j], label)
    return data


def require_rows(table: Table, min_rows: int) -> None:
    """CaseError unless ``table`` has at least ``min_rows`` data rows."""
    if len(table.rows) < min_rows:
        raise _too_few(table, min_rows)

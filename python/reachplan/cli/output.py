"""Writing tables: the format the ``--output`` suffix says, checked before any work is done.

Supported suffixes are :data:`TABLE_FORMATS` (``.csv`` and ``.json``). Parquet is not among
them: pandas writes it only through pyarrow or fastparquet, which reachplan does not depend on.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Optional

from .options import CommandError

__all__ = ["TABLE_FORMATS", "output_format", "check_folder", "write_text", "table_text"]

TABLE_FORMATS = ("csv", "json")
"""Formats of ``--output`` files, named by their suffix."""


def output_format(path: Optional[Path], option: str = "--output",
                  given: Optional[str] = None, default: str = "csv") -> str:
    """The format of an output file: ``given`` (a ``--format`` option) if set, else the
    suffix of ``path``, else ``default`` (no file: stdout). A suffix that is not a supported
    format is a :class:`CommandError` listing the supported ones."""
    if given is not None:
        return given
    if path is None:
        return default
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in TABLE_FORMATS:
        supported = " or ".join(f".{name}" for name in TABLE_FORMATS)
        extra = (" (Parquet needs pyarrow, which reachplan does not depend on)"
                 if suffix == "parquet" else "")
        raise CommandError(f"{option} must end in {supported}{extra}, got {str(path)!r}")
    return suffix


def check_folder(path: Optional[Path], option: str) -> None:
    """The folder an output file goes into must exist (checked before any work)."""
    if path is None:
        return
    if path.is_dir():
        raise CommandError(f"cannot write {option} {str(path)!r}: it is a folder")
    if not path.parent.is_dir():
        raise CommandError(f"cannot write {option} {str(path)!r}: the folder "
                           f"{str(path.parent)!r} does not exist")


def write_text(path: Path, text: str, option: str) -> None:
    """Write ``text`` (UTF-8) to ``path``; an OSError becomes a one-line CommandError."""
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as error:
        raise CommandError(f"cannot write {option} {str(path)!r}: {error.strerror or error}") \
            from None


def _plain(value):
    """A JSON value: NumPy scalars as Python ones, NaN and infinities as None."""
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def table_text(table, output_format: str) -> str:
    """A pandas DataFrame as CSV or JSON, both with floats that read back exactly: JSON is a
    list of records, one object per row, with NaN and infinities as ``null`` (a results table
    has a few hundred rows; this is not a path for samples)."""
    if output_format == "json":
        records = [{str(name): _plain(value) for name, value in row.items()}
                   for row in table.to_dict(orient="records")]
        return json.dumps(records, indent=1, allow_nan=False) + "\n"
    return table.to_csv(index=False, lineterminator="\n")

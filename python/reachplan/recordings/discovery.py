"""Which files hold recordings: the one file discovery of :func:`read_recordings` (and so of
``reachplan fit``)."""

from __future__ import annotations

import fnmatch
import os
import re
from pathlib import Path

from .._validation import _short
from ..exceptions import ArgumentTypeError, DataError

__all__ = ["recording_files", "RECORDING_SUFFIXES", "DOCUMENTATION_NAMES"]

RECORDING_SUFFIXES = (".csv", ".tsv", ".txt", ".c3d")
"""Suffixes (any case) of the files a folder contributes when no ``pattern`` is given."""

DOCUMENTATION_NAMES = frozenset({
    "README", "LICENSE", "LICENCE", "COPYING", "NOTICE", "AUTHORS", "CHANGELOG", "CHANGES",
    "CITATION", "DESCRIPTION", "INSTALL", "MANIFEST",
})
"""File names (before the first dot, any case) that are documentation, never recordings:
``README.txt`` and ``LICENSE.txt`` are skipped in folders even without a ``pattern``."""


def _natural(path: Path):
    """Sort key putting trial_2 before trial_10."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name)]


def _is_recording_name(name: str, pattern: str | None) -> bool:
    if name.startswith("."):  # hidden files, macOS "._" resource forks
        return False
    if pattern is not None:
        return fnmatch.fnmatchcase(name, pattern)
    if name.split(".", 1)[0].upper() in DOCUMENTATION_NAMES:
        return False
    return Path(name).suffix.lower() in RECORDING_SUFFIXES


def recording_files(paths, *, pattern: str | None = None) -> list[Path]:
    """The files that hold recordings, in the order :func:`read_recordings` reads them.

    Parameters
    ----------
    paths : str, Path, or a sequence of them
        Files (always taken, whatever their name) and folders. A folder contributes its files
        (not recursively, hidden files never) in natural order (``trial_2`` before
        ``trial_10``): those whose name matches ``pattern``, or without a pattern every
        ``.csv``, ``.tsv``, ``.txt`` and ``.c3d`` file except documentation
        (:data:`DOCUMENTATION_NAMES`: ``README.txt``, ``LICENSE.txt``, ...).
    pattern : str, optional
        A shell-style pattern for the file names in folders (:func:`fnmatch.fnmatchcase`),
        e.g. ``"*trial*.csv"``; the presets of :data:`PRESETS` bring their own.

    Returns
    -------
    list of Path

    Raises
    ------
    ArgumentTypeError
        ``paths`` or ``pattern`` of the wrong type.
    DataError
        A path that does not exist, a folder without a recording, no path at all.
    """
    if pattern is not None and not isinstance(pattern, str):
        raise ArgumentTypeError(f"pattern must be a str or None, got {_short(pattern)}",
                                "pattern")
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    if isinstance(paths, (bytes, dict)) or not hasattr(paths, "__iter__"):
        raise ArgumentTypeError(
            f"paths must be a path or a sequence of paths, got {_short(paths)}", "paths"
        )
    paths = list(paths)
    for entry in paths:
        if not isinstance(entry, (str, os.PathLike)):
            raise ArgumentTypeError(f"paths must hold file paths, got {_short(entry)}", "paths")
    files: list[Path] = []
    for entry in paths:
        path = Path(entry)
        if path.is_dir():
            try:
                found = sorted((p for p in path.iterdir()
                                if _is_recording_name(p.name, pattern) and p.is_file()),
                               key=_natural)
            except OSError as error:
                raise DataError(f"{path}: cannot list the folder: {error.strerror or error}",
                                "paths") from None
            if not found:
                wanted = (f"files matching {pattern!r}" if pattern is not None else
                          "/".join(RECORDING_SUFFIXES) + " files (other than README, LICENSE, ...)")
                raise DataError(f"{path}: the folder holds no {wanted}", "paths")
            files.extend(found)
        elif path.is_file():
            files.append(path)
        else:
            raise DataError(f"{path}: no such file or folder", "paths")
    if not files:
        raise DataError("paths must name at least one file, got an empty list", "paths")
    return files

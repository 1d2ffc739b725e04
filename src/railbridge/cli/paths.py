"""Output paths given on the command line, checked before any long work starts.

Every command that writes a folder (``--out``) or a figure (``--plot``) checks the path with
these functions first, so that a bad path is one line at once rather than a traceback after a
whole run: a folder option must not name a file, a figure must have an extension matplotlib
can write and a folder that exists, and neither follows a symbolic link.
"""

from __future__ import annotations

import sys
from pathlib import Path

from railbridge.errors import InputError

#: Figure formats matplotlib's Agg, PDF, PS and SVG back ends write without extra packages.
FIGURE_FORMATS = ("png", "pdf", "svg", "svgz", "eps", "ps", "jpg", "jpeg", "tif", "tiff", "webp")


def output_directory(option: str, value: str) -> Path:
    """The folder ``value`` of ``option`` (e.g. ``"--out"``), created if missing.

    Refused in one line: a path that names an existing file, a symbolic link, or a folder that
    cannot be created.
    """
    path = Path(value)
    if path.is_symlink():
        raise InputError(option, value, "a folder path that is not a symbolic link")
    if path.exists() and not path.is_dir():
        raise InputError(option, value, "a folder (this names an existing file)")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        reason = f"a folder that can be created ({error.strerror})"
        raise InputError(option, value, reason) from None
    return path


def figure_file(option: str, value: str) -> Path:
    """The figure file ``value`` of ``option`` (e.g. ``"--plot"``).

    Refused in one line: no extension or one matplotlib cannot write, a folder that does not
    exist, a path that names a folder or a symbolic link. Replacing an existing file is said on
    standard error.
    """
    return output_file(option, value, FIGURE_FORMATS, "a figure file")


def output_file(option: str, value: str, formats: tuple[str, ...], what: str) -> Path:
    """The file ``value`` of ``option``, whose extension must be one of ``formats``.

    The checks of :func:`figure_file` for any kind of output file (``what``, e.g. ``"a
    figure file"``, names it in the message).
    """
    path = Path(value)
    allowed = ", ".join(f".{suffix}" for suffix in formats)
    suffix = path.suffix.lower().lstrip(".")
    if suffix not in formats:
        raise InputError(option, value, f"{what} name ending in one of {allowed}")
    if path.is_symlink():
        raise InputError(option, value, "a file path that is not a symbolic link")
    if path.is_dir():
        raise InputError(option, value, "a file name (this names a folder)")
    parent = path.parent
    if not parent.is_dir():
        raise InputError(option, value, f"a file in a folder that exists ({parent} does not)")
    if path.exists():
        print(f"railbridge: note: {option} replaces the existing file {path}", file=sys.stderr)
    return path

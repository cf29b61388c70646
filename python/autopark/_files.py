"""Reading the files a Python call names: one loader, so every call reports a missing or
oversized file the same way as the CLI does."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Optional, Tuple, Union

#: Largest input file read, bytes (the CLI's ``files::MAX_FILE_BYTES``).
MAX_FILE_BYTES = 64 << 20

PathOrText = Union[str, "os.PathLike[str]"]


def read_text(path: Union[str, "os.PathLike[str]"], what: str = "") -> str:
    """The text of ``path``; raises ``AutoparkError`` naming it when it cannot be read
    or is larger than ``MAX_FILE_BYTES``."""
    from ._native import AutoparkError

    label = f"{what} {os.fspath(path)}".strip()
    try:
        size = os.stat(path).st_size
    except OSError as e:
        raise AutoparkError(f"{label}: cannot read: {e.strerror}") from None
    if size > MAX_FILE_BYTES:
        raise AutoparkError(
            f"{label}: {size} bytes: an input file must be at most {MAX_FILE_BYTES} bytes (64 MiB)"
        )
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise AutoparkError(f"{label}: cannot read: {e}") from None


def text_or_file(value: object, what: str, suffixes: Tuple[str, ...]) -> Tuple[str, str, Optional[Path]]:
    """``(text, name, folder)`` of an argument that is a path (``os.PathLike``, or a one-line
    string naming an existing file or ending in one of ``suffixes``) or the text itself."""
    if isinstance(value, os.PathLike):
        p = Path(value)
        return read_text(p, what), str(p), p.parent
    if isinstance(value, str):
        one_line = "\n" not in value and len(value) < 4096
        if one_line and (value.lower().endswith(suffixes) or os.path.isfile(value)):
            p = Path(value)
            return read_text(p, what), value, p.parent
        return value, f"<{what or 'text'}>", None
    raise TypeError(
        f"argument `{what or 'path_or_text'}`: expected a path or a str, got {type(value).__name__}"
    )

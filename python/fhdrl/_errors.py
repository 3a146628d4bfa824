"""The C++ library's exception types raised from Python with the same message shape ("where: what")."""
from __future__ import annotations

from . import _core


def parameter_error(field: str, what: str) -> _core.ParameterError:
    """A ParameterError whose message names the field first, as the C++ one does."""
    return _core.ParameterError(f"{field}: {what}")


def file_error(path: str, what: str) -> _core.FileError:
    """A FileError whose message starts with the path, as the C++ one does."""
    return _core.FileError(f"{path}: {what}")

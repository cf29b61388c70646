"""Scenarios: TOML as ``autopark run`` reads it, or a dict with the same fields."""

from __future__ import annotations

import copy
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple, Union

from . import _native
from ._files import text_or_file


class Scenario:
    """A checked scenario (see ``README.md``, "Scenarios", for its fields).

    Build it with :meth:`from_toml` or :meth:`from_dict`; both check it at once with the
    library's checks and raise :class:`autopark.AutoparkError` naming the field, the
    value and the rule. A scenario is immutable and picklable (it is sent to Ray
    workers as it is).
    """

    __slots__ = ("_toml", "_data", "_file", "_dir")

    def __init__(self, *, _toml: Optional[str] = None, _data: Any = None,
                 _file: str = "<scenario>", _dir: Optional[str] = None) -> None:
        self._toml = _toml
        self._data = _data
        self._file = _file
        self._dir = _dir
        _native.scenario_summary(self)

    @classmethod
    def from_toml(cls, path_or_str: Union[str, "os.PathLike[str]"]) -> "Scenario":
        """Reads a scenario file (a path, or a one-line string naming a ``.toml`` file),
        or parses TOML text. A controller file the scenario names is taken relative to
        the file's folder, as the CLI does."""
        text, name, folder = text_or_file(path_or_str, "scenario", (".toml",))
        return cls(_toml=text, _file=name, _dir=None if folder is None else str(folder))

    @classmethod
    def from_dict(cls, data: Mapping, name: str = "<dict>") -> "Scenario":
        """A scenario from a dict with the TOML file's fields (what :meth:`to_dict`
        returns). The dict is copied."""
        if not isinstance(data, Mapping):
            raise TypeError(f"argument `data`: expected a dict, got {type(data).__name__}")
        return cls(_data=copy.deepcopy(dict(data)), _file=name)

    def to_dict(self) -> Dict[str, Any]:
        """The scenario's fields as a dict (every default filled in); ``from_dict`` takes
        it back."""
        return _native.scenario_to_dict(self)

    @property
    def name(self) -> str:
        """The scenario's name."""
        return _native.scenario_summary(self)[0]

    @property
    def space_ids(self) -> List[str]:
        """The ids of its spaces, in file order."""
        return list(_native.scenario_summary(self)[1])

    @property
    def start(self) -> Tuple[float, float, float]:
        """The start pose ``(x_m, y_m, theta_rad)`` of the rear-axle centre."""
        return tuple(_native.scenario_summary(self)[2])  # type: ignore[return-value]

    def controller_file(self) -> Optional[Path]:
        """The controller FLL file the scenario names, resolved against its folder."""
        f = self.to_dict().get("controller", {}).get("file")
        if not f:
            return None
        return Path(self._dir) / f if self._dir else Path(f)

    def __getstate__(self) -> Tuple[Any, ...]:
        return (self._toml, self._data, self._file, self._dir)

    def __setstate__(self, state: Tuple[Any, ...]) -> None:
        self._toml, self._data, self._file, self._dir = state

    def __repr__(self) -> str:
        return f"Scenario(name={self.name!r}, file={self._file!r})"

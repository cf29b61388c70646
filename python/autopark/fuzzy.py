"""The general Mamdani fuzzy engine (crate ``fuzzy``), evaluated over NumPy arrays.

>>> e = Engine.from_fll("controllers/paper-unoptimised.fll")  # doctest: +SKIP
>>> e.evaluate(u1=np.zeros(5), u2=0.0, d_e=5.0, theta_e_in=20.0)  # doctest: +SKIP
"""

from __future__ import annotations

import os
from typing import Dict, List, Tuple, Union

import numpy as np

from . import _native
from ._files import text_or_file


class Engine:
    """A fuzzy engine read from FLL (fuzzylite's format)."""

    __slots__ = ("_native",)

    def __init__(self, native: "_native.FuzzyEngine") -> None:
        self._native = native

    @classmethod
    def from_fll(cls, path_or_text: Union[str, "os.PathLike[str]"]) -> "Engine":
        """Reads an ``.fll`` file (a path, or a one-line string naming it) or FLL text;
        errors name the line and the rule."""
        text, _, _ = text_or_file(path_or_text, "fll", (".fll",))
        return cls(_native.FuzzyEngine.from_fll(text))

    def to_fll(self) -> str:
        """The engine as FLL text."""
        return self._native.to_fll()

    @property
    def inputs(self) -> List[Tuple[str, float, float]]:
        """``(name, min, max)`` of each input."""
        return self._native.inputs()

    @property
    def outputs(self) -> List[Tuple[str, float, float]]:
        """``(name, min, max)`` of each output."""
        return self._native.outputs()

    def evaluate(self, **inputs: "np.typing.ArrayLike") -> Dict[str, np.ndarray]:
        """Evaluates at every point: one keyword per input, each an array or a number,
        broadcast together (NumPy's rules). Returns one float64 array per output, of the
        broadcast shape. The points are evaluated in Rust with the GIL released, split
        over the cores. A missing or unknown input, or a NaN or infinite value, raises
        :class:`autopark.AutoparkError` naming the input (and the point)."""
        names = [n for n, _, _ in self.inputs]
        unknown = sorted(set(inputs) - set(names))
        if unknown:
            raise _native.AutoparkError(
                f"input `{unknown[0]}`: no such input (the engine's inputs: {', '.join(names)})"
            )
        missing = [n for n in names if n not in inputs]
        if missing:
            raise _native.AutoparkError(
                f"input `{missing[0]}`: missing (the engine's inputs: {', '.join(names)})"
            )
        arrays = []
        for n in names:
            try:
                arrays.append(np.asarray(inputs[n], dtype=np.float64))
            except (TypeError, ValueError) as e:
                raise TypeError(f"input `{n}`: not an array of numbers: {e}") from None
        try:
            shaped = np.broadcast_arrays(*arrays)
        except ValueError:
            shapes = ", ".join(f"{n}{a.shape}" for n, a in zip(names, arrays))
            raise _native.AutoparkError(f"inputs of shapes {shapes}: cannot be broadcast together") from None
        shape = shaped[0].shape if shaped else ()
        flat = [np.ascontiguousarray(a, dtype=np.float64).ravel() for a in shaped]
        outs = self._native.evaluate_arrays(flat)
        return {n: o.reshape(shape) for (n, _, _), o in zip(self.outputs, outs)}

    def __repr__(self) -> str:
        return f"fuzzy.Engine(inputs={[n for n, _, _ in self.inputs]}, outputs={[n for n, _, _ in self.outputs]})"

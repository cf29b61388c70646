"""General place/transition Petri nets (crate ``petri``): PNML, firing, the reachability
graph and the structural analysis (P/T-invariants, siphons, traps, Commoner's
condition)."""

from __future__ import annotations

import os
from typing import List, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._files import text_or_file


class Reachability(NamedTuple):
    """A reachability graph: ``markings[i]`` is marking ``i`` (tokens per place, in
    :attr:`Net.places` order), ``edges`` are ``(from, transition, to)``; ``complete`` is
    False when the search stopped at ``max_markings``."""

    markings: np.ndarray
    edges: List[Tuple[int, str, int]]
    complete: bool


def _marking(m: "Sequence[int] | np.ndarray") -> List[int]:
    a = np.asarray(m)
    if a.ndim != 1 or not (np.issubdtype(a.dtype, np.integer) or a.size == 0):
        raise TypeError("argument `marking`: expected a 1-D sequence of non-negative ints")
    if a.size and (a.min() < 0 or a.max() >= 2**32):
        raise _native.AutoparkError(f"argument `marking` = {a.tolist()}: tokens must lie in [0, 2^32)")
    return [int(x) for x in a]


class Net:
    """A place/transition net."""

    __slots__ = ("_native",)

    def __init__(self, native: "_native.PetriNet") -> None:
        self._native = native

    @classmethod
    def from_pnml(cls, path_or_text: Union[str, "os.PathLike[str]"]) -> "Net":
        """Reads a PNML file (a path, or a one-line string naming it) or PNML text."""
        text, _, _ = text_or_file(path_or_text, "pnml", (".pnml", ".xml"))
        return cls(_native.PetriNet.from_pnml(text))

    def to_pnml(self) -> str:
        """The net as PNML text."""
        return self._native.to_pnml()

    @property
    def places(self) -> List[str]:
        """Place ids, in marking order."""
        return self._native.places()

    @property
    def transitions(self) -> List[str]:
        """Transition ids."""
        return self._native.transitions()

    @property
    def initial_marking(self) -> np.ndarray:
        """M0, tokens per place."""
        return np.array(self._native.initial_marking(), dtype=np.int64)

    def enabled(self, marking: "Optional[Sequence[int]]" = None) -> List[str]:
        """Transitions enabled at ``marking`` (default M0)."""
        m = self._native.initial_marking() if marking is None else _marking(marking)
        return self._native.enabled(m)

    def fire(self, marking: "Sequence[int]", transition: str) -> np.ndarray:
        """The marking after firing ``transition`` at ``marking``; raises
        :class:`autopark.AutoparkError` when it is not enabled there."""
        if not isinstance(transition, str):
            raise TypeError(f"argument `transition`: expected a transition id (str), got {type(transition).__name__}")
        return np.array(self._native.fire(_marking(marking), transition), dtype=np.int64)

    def reachability(self, marking: "Optional[Sequence[int]]" = None, max_markings: int = 100_000) -> Reachability:
        """The reachability graph from ``marking`` (default M0), breadth first, at most
        ``max_markings`` markings (at most 10^7)."""
        m = None if marking is None else _marking(marking)
        if isinstance(max_markings, bool) or not isinstance(max_markings, (int, np.integer)) or max_markings < 1:
            raise _native.AutoparkError(f"argument `max_markings` = {max_markings!r}: must be an int >= 1")
        ms, edges, complete = self._native.reachability(m, int(max_markings))
        arr = np.array(ms, dtype=np.int64).reshape(len(ms), len(self.places))
        return Reachability(arr, [tuple(e) for e in edges], complete)

    def p_invariants(self) -> np.ndarray:
        """Minimal-support P-invariants: one row of weights per invariant (places as
        columns)."""
        rows = self._native.p_invariants()
        return np.array(rows, dtype=np.int64).reshape(len(rows), len(self.places))

    def t_invariants(self) -> np.ndarray:
        """Minimal-support T-invariants: one row of counts per invariant (transitions
        as columns)."""
        rows = self._native.t_invariants()
        return np.array(rows, dtype=np.int64).reshape(len(rows), len(self.transitions))

    def minimal_siphons(self) -> Tuple[List[List[str]], bool]:
        """The minimal siphons (place ids), and whether the list is complete."""
        return self._native.minimal_siphons()

    def minimal_traps(self) -> Tuple[List[List[str]], bool]:
        """The minimal traps (place ids), and whether the list is complete."""
        return self._native.minimal_traps()

    def commoner(self) -> Tuple[Optional[bool], Optional[List[str]]]:
        """Commoner's condition: ``(holds, a failing siphon)``; ``holds`` is None when
        the siphon search stopped at its bound."""
        return self._native.commoner()

    def __repr__(self) -> str:
        return f"petri.Net(places={len(self.places)}, transitions={len(self.transitions)})"

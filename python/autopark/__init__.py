"""autopark from Python.

Scenarios (:class:`Scenario`), one plan (:func:`plan`) and a closed-loop run
(:func:`simulate`), as the ``autopark`` CLI makes them, with NumPy trajectories; and the
general engines: :mod:`autopark.fuzzy`, :mod:`autopark.petri`,
:mod:`autopark.reeds_shepp`, :mod:`autopark.tpcap`, :mod:`autopark.batch`.

Every error the library finds in an input is raised as :class:`AutoparkError` (a
``ValueError``) with the library's message, which names the file or field, the value and
the rule; a wrong argument type is a ``TypeError``.
"""

from __future__ import annotations

from ._native import AutoparkError
from .scenario import Scenario
from .results import PlanResult, SimResult, plan, simulate
from . import batch, fuzzy, petri, reeds_shepp, tpcap

__all__ = [
    "AutoparkError",
    "Scenario",
    "PlanResult",
    "SimResult",
    "plan",
    "simulate",
    "batch",
    "fuzzy",
    "petri",
    "reeds_shepp",
    "tpcap",
]

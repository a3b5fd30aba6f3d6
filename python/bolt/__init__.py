"""bolt: LTLf, LDLf and PLTLf formulas to minimal DFAs, trace checking, and restraining bolts.

The engine is the Rust crate ``bolt``; this package binds it with PyO3. Everything runs in the
calling process (no subprocess), and the long computations (translation, ``Monitor.step_many``)
release the GIL.

Quick tour::

    import bolt
    dfa = bolt.translate("G(request -> F grant)")
    dfa.num_states                                # 3
    dfa.accepts([{"request"}, {"grant"}])         # True
    m = bolt.Monitor("G(request -> F grant)")
    m.step({"request"})                           # ['currently_violated']
    bolt.check("F done", [[{"a"}, {"done"}], [{"a"}]], ignore_unknown=True)

``bolt.gym.RestrainingBoltWrapper`` restrains any Gymnasium environment and ``bolt.agents``
learns over it with the engine's tabular learners.
"""

from __future__ import annotations

import copyreg as _copyreg
from typing import Literal

from . import _bolt
from ._bolt import (
    VERDICTS,
    AutomatonError,
    Bolt,
    BoltError,
    Dfa,
    Formula,
    Monitor,
    ParseError,
    Spec,
    SpecError,
    TraceError,
    TranslateError,
    check,
    family,
    parse,
    translate,
)

__version__ = "0.1.0"

Verdict = Literal[
    "permanently_satisfied",
    "permanently_violated",
    "currently_satisfied",
    "currently_violated",
]
"""The four RV-LTL verdicts, as ``Monitor`` and ``check`` return them."""

__all__ = [
    "VERDICTS",
    "AutomatonError",
    "Bolt",
    "BoltError",
    "Dfa",
    "Formula",
    "Monitor",
    "ParseError",
    "Spec",
    "SpecError",
    "TraceError",
    "TranslateError",
    "Verdict",
    "check",
    "family",
    "parse",
    "translate",
]


# Pickling goes through the JSON form of the DFAs (and the text of formulas and specs), so
# objects travel between processes and machines (multiprocessing, Dask, Ray). A Monitor or a
# Bolt keeps its formulas and options; it is restored at the empty prefix / a new episode.


def _restore_dfa(text: str) -> Dfa:
    return Dfa.from_json(text)


def _restore_formula(text: str) -> Formula:
    return parse(text)


def _restore_spec(text: str, overrides: list[tuple[str, int]], name: str) -> Spec:
    return Spec(text, params=dict(overrides), name=name)


def _restore_monitor(dfas: dict[str, Dfa], ignore_unknown: bool, explain: bool) -> Monitor:
    return Monitor(dfas, ignore_unknown=ignore_unknown, explain=explain)


def _restore_bolt(rules: list[tuple[str, Dfa, float]], options: dict) -> Bolt:
    return Bolt(rules, **options)


def _reduce_monitor(m: Monitor):
    # The formulas and options travel, not the position: a restored monitor is at the empty
    # prefix (as after reset()), which is what workers checking traces of their own start from.
    return _restore_monitor, (m.dfas, m.ignore_unknown, m.explains)


def _reduce_bolt(b: Bolt):
    # A restored bolt starts a new episode (as after reset()): episodes restart whenever
    # environments are copied to workers, so the rules and options are what travels.
    return _restore_bolt, (b.rules, b.options)


_copyreg.pickle(Dfa, lambda d: (_restore_dfa, (d.to_json(),)))
_copyreg.pickle(Formula, lambda f: (_restore_formula, (str(f),)))
_copyreg.pickle(Spec, lambda s: (_restore_spec, (s.text, s.overrides, s.name)))
_copyreg.pickle(Monitor, _reduce_monitor)
_copyreg.pickle(Bolt, _reduce_bolt)

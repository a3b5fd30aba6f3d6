"""Type stubs of the extension module ``bolt._bolt`` (re-exported by ``bolt``)."""

from __future__ import annotations

import os
from typing import Any, Iterable, Literal, Mapping, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

VerdictName = Literal[
    "permanently_satisfied",
    "permanently_violated",
    "currently_satisfied",
    "currently_violated",
]
Dialect = Literal["default", "spot", "tl-grammars", "ltlf2dfa", "flloat", "lydia"]
EmptyTrace = Literal["exclude", "include"]
Strategy = Literal["direct", "compositional"]
Minimization = Literal["auto", "moore", "hopcroft"]
RewardMode = Literal["on-entry", "while-accepting", "at-end"]

Letter = Union[
    Iterable[str], Mapping[str, bool], Sequence[bool], npt.NDArray[np.bool_]
]
"""The true fluents of one step: a set/list/tuple of names, a dict name -> bool, or booleans in
fluent order."""
Trace = Union[Sequence[Letter], npt.NDArray[np.bool_]]
"""A sequence of letters, or a 2-D bool array (steps x fluents)."""
FormulaLike = Union[str, "Formula", os.PathLike[str]]
SpecLike = Union[FormulaLike, "Spec"]
Rules = list[tuple[str, "Dfa", float]]

VERDICTS: list[VerdictName]
"""The verdict names in code order (the codes `Monitor.step_many(out=...)` writes)."""

class BoltError(Exception):
    """Base class of every error bolt raises."""

class ParseError(BoltError):
    """A formula or spec did not parse; ``str(e)`` shows the place as the ``bolt`` command does."""

    message: str
    span: tuple[int, int]
    line: int
    column: int
    expected: list[str]

class SpecError(ParseError):
    """A spec document is malformed or does not expand."""

class TranslateError(BoltError):
    """A formula could not be translated (state limit, unsupported nesting, alphabet)."""

class TraceError(BoltError):
    """A trace or letter is malformed (unknown fluent, wrong shape, malformed trace file)."""

    message: str
    trace: int
    line: int
    column: int | None

class AutomatonError(BoltError):
    """A DFA could not be read, exported or combined."""

class Formula:
    """A parsed formula; ``str(f)`` prints it in the default dialect (explicit X[!] / WX)."""

    @property
    def atoms(self) -> list[str]:
        """The atoms, in order of first appearance."""
    @property
    def size(self) -> int:
        """Operators and leaves of the formula as a tree."""
    def to_string(self, dialect: Dialect = "default") -> str:
        """The formula as text in ``dialect``."""

class Spec:
    """A spec document (``.bolt``): parameters, fluents, definitions, named formulas with rewards."""

    def __init__(
        self, text: str, *, params: Mapping[str, int] | None = None, name: str = "<spec>"
    ) -> None: ...
    @staticmethod
    def load(path: str | os.PathLike[str], *, params: Mapping[str, int] | None = None) -> Spec:
        """Read a spec document from a file."""
    @property
    def text(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def overrides(self) -> list[tuple[str, int]]: ...
    @property
    def params(self) -> list[tuple[str, int]]:
        """Every parameter with its value, in declaration order."""
    @property
    def fluents(self) -> list[str]:
        """Every declared fluent, in declaration order."""
    @property
    def formulas(self) -> list[tuple[str, float, Formula]]:
        """(name, reward, formula) of every named formula, in document order."""
    @property
    def dialect(self) -> str: ...

def parse(text: str, *, dialect: Dialect = "default") -> Formula:
    """Parse one formula; raises ParseError with the located message."""

def family(name: str, n: int, *, dialect: Dialect = "default", seed: int = 0) -> str:
    """Member ``n`` of a scaling family of ``bolt scale`` as text."""

@overload
def translate(
    formula_or_spec: FormulaLike,
    *,
    dialect: Dialect = "default",
    empty_trace: EmptyTrace = "exclude",
    strategy: Strategy = "compositional",
    fluents: Sequence[str] | None = None,
    minimization: Minimization = "auto",
    max_states: int = 4_000_000,
) -> Dfa: ...
@overload
def translate(
    formula_or_spec: Spec,
    *,
    dialect: Dialect = "default",
    empty_trace: EmptyTrace = "exclude",
    strategy: Strategy = "compositional",
    fluents: Sequence[str] | None = None,
    minimization: Minimization = "auto",
    max_states: int = 4_000_000,
) -> dict[str, Dfa]: ...

class Dfa:
    """A minimal complete DFA over named fluents (states 0 .. num_states - 1)."""

    @property
    def num_states(self) -> int: ...
    @property
    def initial(self) -> int: ...
    @property
    def accepting(self) -> list[int]: ...
    @property
    def fluents(self) -> list[str]: ...
    def is_accepting(self, state: int) -> bool: ...
    def step(self, state: int, letter: Letter) -> int: ...
    def run(self, trace: Trace) -> int: ...
    def accepts(self, trace: Trace) -> bool: ...
    def is_empty(self) -> bool: ...
    def witness(self) -> list[frozenset[str]] | None:
        """A shortest accepted trace, or None when the language is empty."""
    def equivalent(self, other: Dfa) -> list[frozenset[str]] | None:
        """None when both accept the same traces, else a shortest distinguishing trace."""
    def to_json(self) -> str: ...
    def to_hoa(self) -> str: ...
    def to_dot(self) -> str: ...
    def to_mona(self) -> str: ...
    @staticmethod
    def from_json(text: str) -> Dfa: ...
    def stats(self) -> dict[str, Any]:
        """states, accepting, edges (None past the counting budget), diagram_nodes, fluents, seconds."""

class Monitor:
    """RV-LTL monitor of one formula or of every formula of a spec."""

    def __init__(
        self,
        spec: SpecLike | Dfa | Sequence[Dfa] | Mapping[str, Dfa],
        *,
        dialect: Dialect = "default",
        empty_trace: EmptyTrace = "exclude",
        ignore_unknown: bool = False,
        explain: bool = False,
    ) -> None: ...
    def step(self, letter: Letter) -> list[VerdictName]: ...
    def step_many(
        self, letters: npt.NDArray[np.bool_], *, out: npt.NDArray[np.uint8] | None = None
    ) -> list[VerdictName]:
        """Read every row of a (steps x fluents) bool array, GIL released."""
    def run(self, trace: Trace) -> list[VerdictName]: ...
    def reset(self) -> None: ...
    def results(self) -> dict[str, VerdictName]: ...
    def explain(self, name: str) -> str | None: ...
    @property
    def verdicts(self) -> list[VerdictName]: ...
    @property
    def states(self) -> list[int]: ...
    @property
    def steps(self) -> int: ...
    @property
    def permanent_at(self) -> list[int | None]: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def fluents(self) -> list[str]: ...
    @property
    def ignore_unknown(self) -> bool: ...
    @property
    def explains(self) -> bool: ...
    @property
    def dfas(self) -> dict[str, Dfa]: ...
    def __len__(self) -> int: ...

def check(
    spec: SpecLike | Monitor | Dfa | Sequence[Dfa] | Mapping[str, Dfa],
    traces: Iterable[Trace] | str | os.PathLike[str],
    *,
    dialect: Dialect = "default",
    empty_trace: EmptyTrace = "exclude",
    ignore_unknown: bool = False,
    trace_format: Literal["jsonl", "csv", "json"] | None = None,
) -> list[dict[str, VerdictName]]:
    """The final verdicts of every trace (one dict formula name -> verdict per trace)."""

class Bolt:
    """A restraining bolt: one DFA per rule, rewards, shaping potentials, episode ends."""

    def __init__(
        self,
        spec: SpecLike | Rules,
        *,
        fluents: Sequence[str] | None = None,
        dialect: Dialect = "default",
        empty_trace: EmptyTrace = "exclude",
        reward_mode: RewardMode = "on-entry",
        shaping: bool = True,
        shaping_scale: float = 1.0,
        gamma: float = 0.99,
        terminate_on_violation: bool = True,
        terminate_on_acceptance: bool = False,
        max_episode_steps: int | None = None,
        violation_reward: float = 0.0,
        ignore_unknown: bool = False,
    ) -> None: ...
    def reset(self) -> npt.NDArray[np.int64]: ...
    def step(
        self, letter: Letter, reward: float = 0.0, terminated: bool = False, truncated: bool = False
    ) -> tuple[float, bool, bool, npt.NDArray[np.int64]]:
        """(reward + bolt reward + shaping, terminated, truncated, DFA states as an int64
        vector)."""
    @property
    def states(self) -> npt.NDArray[np.int64]: ...
    @property
    def num_states(self) -> list[int]: ...
    @property
    def names(self) -> list[str]: ...
    @property
    def rewards(self) -> list[float]: ...
    @property
    def fluents(self) -> list[str]: ...
    @property
    def rules(self) -> Rules: ...
    @property
    def options(self) -> dict[str, Any]: ...
    @property
    def last_reward(self) -> float: ...
    @property
    def last_shaping(self) -> float: ...
    @property
    def done(self) -> bool: ...
    @property
    def potential(self) -> float: ...
    def potential_of(self, states: Sequence[int]) -> float: ...
    @property
    def violated(self) -> bool: ...
    @property
    def accepting(self) -> bool: ...
    def encode(self, observation: int, num_observations: int) -> int: ...
    def num_agent_states(self, num_observations: int) -> int: ...
    def prepare_counterfactuals(self, limit: int = 65536) -> int: ...

class Learner:
    """The engine's tabular learner (see bolt.agents)."""

    def __init__(
        self,
        algorithm: Literal["q", "sarsa", "nsarsa", "nq", "crm"],
        num_states: int,
        num_actions: int,
        *,
        gamma: float = 0.99,
        epsilon: float = 0.1,
        epsilon_end: float | None = None,
        epsilon_episodes: int | None = None,
        alpha: float | None = 0.1,
        n: int = 8,
        q_init: float = 0.0,
        seed: int = 0,
    ) -> None: ...
    def begin_episode(self, episode: int) -> None: ...
    def act(self, state: int) -> int: ...
    def greedy(self, state: int) -> int: ...
    def update(
        self,
        state: int,
        action: int,
        reward: float,
        next_state: int,
        terminated: bool,
        truncated: bool,
        bolt: Bolt | None = None,
    ) -> int: ...
    def q_values(self, state: int) -> list[float]: ...
    @property
    def updates(self) -> int: ...
    @property
    def epsilon(self) -> float: ...
    @property
    def num_states(self) -> int: ...
    @property
    def num_actions(self) -> int: ...

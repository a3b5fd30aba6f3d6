"""Tabular agents over a restrained environment, with the engine's learners.

``QLearning``, ``Sarsa``, ``NStepSarsa``, ``NStepQ`` and ``CRM`` (Q-learning with counterfactual
experiences over the DFA states, Toro Icarte et al. 2022) learn over the product of a discrete
observation and the bolt's DFA states, encoded as one index
``obs + n · (q_1 + |Q_1| · (q_2 + …))``. The update rules run in Rust (``bolt.agents.Learner``);
``train`` is a plain Python loop over any ``bolt.gym.RestrainingBoltWrapper`` whose original
observation space is ``Discrete`` (Taxi, FrozenLake, CliffWalking, …), or over one whose
observations an ``encode`` function maps to ``0 .. num_observations``.

Example::

    env = RestrainingBoltWrapper(gymnasium.make("Taxi-v3"), spec, label)
    agent = bolt.agents.QLearning(env, seed=0)
    curve = bolt.agents.train(env, agent, episodes=2000, seed=0)
    bolt.agents.evaluate(env, agent, seed=0)["goal"]
"""

from __future__ import annotations

from typing import Any, Callable, ClassVar, Literal, TypedDict

from gymnasium import spaces

from ._bolt import Learner
from .gym import RestrainingBoltWrapper

__all__ = [
    "CRM",
    "Learner",
    "NStepQ",
    "NStepSarsa",
    "QLearning",
    "Sarsa",
    "TabularAgent",
    "Episode",
    "evaluate",
    "train",
]


class Episode(TypedDict):
    """One row of a learning curve."""

    episode: int
    steps: int
    total_steps: int
    reward: float
    goal: bool
    violated: bool


class TabularAgent:
    """A tabular learner over (observation, DFA states) of a restrained environment.

    Args:
        env: the restrained environment.
        num_observations: observations of the original environment (default: its
            ``Discrete`` space's ``n``).
        encode: maps an original observation to ``0 .. num_observations`` (default ``int``).
        gamma, epsilon, alpha, n, q_init, seed: the learner's parameters (``alpha=None`` is
            the 1/N step size; ``n`` only matters for the n-step learners). ε falls linearly
            to ``epsilon_end`` over ``epsilon_episodes`` episodes when both are given.
    """

    algorithm: ClassVar[Literal["q", "sarsa", "nsarsa", "nq", "crm"]] = "q"

    def __init__(
        self,
        env: RestrainingBoltWrapper,
        *,
        num_observations: int | None = None,
        encode: Callable[[Any], int] = int,
        gamma: float = 0.99,
        epsilon: float = 0.1,
        epsilon_end: float | None = None,
        epsilon_episodes: int | None = None,
        alpha: float | None = 0.1,
        n: int = 8,
        q_init: float = 0.0,
        seed: int = 0,
    ) -> None:
        if num_observations is None:
            inner = env.env.observation_space
            if not isinstance(inner, spaces.Discrete):
                raise TypeError(
                    "a tabular agent needs a Discrete observation space, or num_observations "
                    f"and encode; this one is {inner}"
                )
            num_observations = int(inner.n)
            offset = int(inner.start)

            def encode(obs: Any) -> int:
                return int(obs) - offset

        self.env = env
        self.bolt = env.bolt
        self.num_observations = num_observations
        self.encode = encode
        self._radix = []
        radix = num_observations
        for size in self.bolt.num_states:
            self._radix.append(radix)
            radix *= size
        self.learner = Learner(
            self.algorithm,
            self.bolt.num_agent_states(num_observations),
            _num_actions(env),
            gamma=gamma,
            epsilon=epsilon,
            epsilon_end=epsilon_end,
            epsilon_episodes=epsilon_episodes,
            alpha=alpha,
            n=n,
            q_init=q_init,
            seed=seed,
        )
        if self.algorithm == "crm":
            self.bolt.prepare_counterfactuals()

    def state(self, observation: tuple[Any, Any]) -> int:
        """The learner state of a restrained observation (original observation, DFA states)."""
        obs, dfa_states = observation
        s = self.encode(obs)
        for q, r in zip(dfa_states.tolist(), self._radix):
            s += q * r
        return s

    def act(self, observation: tuple[Any, Any]) -> int:
        """An ε-greedy action."""
        return self.learner.act(self.state(observation))

    def greedy(self, observation: tuple[Any, Any]) -> int:
        """The greedy action."""
        return self.learner.greedy(self.state(observation))


def _num_actions(env: RestrainingBoltWrapper) -> int:
    if not isinstance(env.action_space, spaces.Discrete):
        raise TypeError(f"a tabular agent needs a Discrete action space, not {env.action_space}")
    return int(env.action_space.n)


class QLearning(TabularAgent):
    """Q-learning over (observation, DFA states)."""

    algorithm = "q"


class Sarsa(TabularAgent):
    """One-step SARSA."""

    algorithm = "sarsa"


class NStepSarsa(TabularAgent):
    """n-step SARSA (the learner of the restraining-bolt paper)."""

    algorithm = "nsarsa"


class NStepQ(TabularAgent):
    """Watkins-style n-step Q-learning."""

    algorithm = "nq"


class CRM(TabularAgent):
    """Q-learning with counterfactual experiences from every other combination of DFA states."""

    algorithm = "crm"


def train(
    env: RestrainingBoltWrapper,
    agent: TabularAgent,
    episodes: int,
    *,
    seed: int | None = None,
    fixed_seed: bool = False,
) -> list[Episode]:
    """Train ``agent`` for ``episodes`` episodes; returns the learning curve, one row per
    episode (its environment steps, total reward with the bolt's, whether every rule was
    satisfied at its end, whether one was violated). Episode ``i`` is reset with seed
    ``seed + i`` when ``seed`` is given, or with ``seed`` itself with ``fixed_seed`` (one
    layout of a procedurally generated environment)."""
    learner, bolt = agent.learner, agent.bolt
    crm = bolt if agent.algorithm == "crm" else None
    curve: list[Episode] = []
    total_steps = 0
    for episode in range(episodes):
        learner.begin_episode(episode)
        if seed is None:
            obs, _ = env.reset()
        else:
            obs, _ = env.reset(seed=seed if fixed_seed else seed + episode)
        s = agent.state(obs)
        a = learner.act(s)
        ret, steps = 0.0, 0
        while True:
            obs, r, terminated, truncated, _ = env.step(a)
            r = float(r)
            s2 = agent.state(obs)
            a = learner.update(s, a, r, s2, terminated, truncated, crm)
            ret += r
            steps += 1
            if terminated or truncated:
                break
            s = s2
        total_steps += steps
        curve.append(
            Episode(
                episode=episode,
                steps=steps,
                total_steps=total_steps,
                reward=ret,
                goal=bolt.accepting,
                violated=bolt.violated,
            )
        )
    return curve


def evaluate(
    env: RestrainingBoltWrapper,
    agent: TabularAgent,
    *,
    seed: int | None = None,
    max_steps: int = 10_000,
) -> Episode:
    """Run one greedy episode (reset with ``seed``); ``goal`` says whether every rule was
    satisfied at its end."""
    obs, _ = env.reset(seed=seed)
    ret, steps = 0.0, 0
    while steps < max_steps:
        obs, r, terminated, truncated, _ = env.step(agent.greedy(obs))
        ret += float(r)
        steps += 1
        if terminated or truncated:
            break
    bolt = agent.bolt
    return Episode(
        episode=0,
        steps=steps,
        total_steps=steps,
        reward=ret,
        goal=bolt.accepting,
        violated=bolt.violated,
    )

"""Restraining any Gymnasium environment with a bolt.

``RestrainingBoltWrapper(env, spec, labeling_fn)`` steps a ``bolt.Bolt`` on the fluents that
``labeling_fn(observation, info)`` reports after every environment step (the agent never needs
to see them), adds the bolt's rewards (and, with ``shaping``, a potential-based shaping term that
leaves optimal policies unchanged) to the environment's, and ends the episode when a rule can no
longer be satisfied (``terminate_on_violation``). The observation becomes the pair
``(original observation, DFA states)`` in the space
``Tuple((env.observation_space, MultiDiscrete(bolt.num_states)))``; the DFA states are a
NumPy int64 vector, one entry per rule. The bolt reads one letter per step, the fluents of the state the step
reached (not those of the state ``reset`` returns), so an episode of T steps is a trace of T
letters.

For libraries that want a flat observation (stable-baselines3), wrap once more with
``gymnasium.wrappers.FlattenObservation``: it one-hot encodes discrete parts and the DFA states.

The wrapper costs one call into Rust per step (the letter read, every DFA stepped, rewards and
ending decided there); what ``labeling_fn`` costs is the user's.
"""

from __future__ import annotations

from typing import Any, Callable

import gymnasium
import numpy as np
from gymnasium import spaces

from . import Bolt

Letter = Any
"""What a labelling function returns: a set (or list, tuple, frozenset) of the names of the
fluents that are true, a dict of fluent name to truth value, or booleans in fluent order."""

__all__ = ["RestrainingBoltWrapper"]


class RestrainingBoltWrapper(gymnasium.Wrapper, gymnasium.utils.RecordConstructorArgs):
    """A Gymnasium environment restrained by a bolt.

    Args:
        env: any Gymnasium environment.
        spec: what ``bolt.Bolt`` takes (a formula, a ``bolt.Spec``, a ``.bolt`` path, a list of
            (name, Dfa, reward) rules), or a ``bolt.Bolt`` (its options then apply as given).
        labeling_fn: ``(observation, info) -> letter``, the fluents true in the state a step
            reached.
        shaping: add the potential-based shaping term γΦ(q′) − Φ(q) to the reward.
        terminate_on_violation: end the episode (``terminated``) as soon as some rule can no
            longer be satisfied.
        terminate_on_acceptance: end the episode when every rule is satisfied.
        gamma: the learner's discount, used by the shaping term.
        **bolt_options: further keywords of ``bolt.Bolt``: ``violation_reward`` (added on the
            step a rule becomes impossible to satisfy; a penalty there keeps an agent from
            ending episodes on purpose when the environment charges for every step),
            ``reward_mode``, ``shaping_scale``, ``fluents``, ``ignore_unknown``, ``dialect``,
            ``empty_trace``, ``max_episode_steps``.
    """

    def __init__(
        self,
        env: gymnasium.Env,
        spec: Any,
        labeling_fn: Callable[[Any, dict[str, Any]], Letter],
        *,
        shaping: bool = True,
        terminate_on_violation: bool = True,
        terminate_on_acceptance: bool = False,
        gamma: float = 0.99,
        **bolt_options: Any,
    ) -> None:
        gymnasium.utils.RecordConstructorArgs.__init__(
            self,
            spec=spec,
            labeling_fn=labeling_fn,
            shaping=shaping,
            terminate_on_violation=terminate_on_violation,
            terminate_on_acceptance=terminate_on_acceptance,
            gamma=gamma,
            **bolt_options,
        )
        gymnasium.Wrapper.__init__(self, env)
        if isinstance(spec, Bolt):
            self.bolt = spec
        else:
            self.bolt = Bolt(
                spec,
                shaping=shaping,
                terminate_on_violation=terminate_on_violation,
                terminate_on_acceptance=terminate_on_acceptance,
                gamma=gamma,
                **bolt_options,
            )
        self.labeling_fn = labeling_fn
        self.observation_space = spaces.Tuple(
            (env.observation_space, spaces.MultiDiscrete(self.bolt.num_states))
        )
        self._bolt_step = self.bolt.step

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[tuple[Any, np.ndarray], dict[str, Any]]:
        obs, info = self.env.reset(seed=seed, options=options)
        return (obs, self.bolt.reset()), info

    def step(
        self, action: Any
    ) -> tuple[tuple[Any, np.ndarray], float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        reward, terminated, truncated, states = self._bolt_step(
            self.labeling_fn(obs, info), float(reward), terminated, truncated
        )
        return (obs, states), reward, terminated, truncated, info

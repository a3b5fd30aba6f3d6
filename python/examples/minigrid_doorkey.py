"""MiniGrid DoorKey restrained by a bolt: get the key, then open the door, then reach the goal.

    python examples/minigrid_doorkey.py [--episodes 3000] [--size 5] [--seed 0]

Needs `pip install minigrid`. The wrapper is the generic `RestrainingBoltWrapper`: its labelling
function reads the three fluents from the environment (the agent carries the key, the door is
open, the agent stands on the goal), and the bolt pays 1 on entering acceptance with shaping
from the DFA's distance to acceptance. Learning is tabular Q-learning over (agent position,
direction, key, door, DFA state), on one fixed layout (every episode is reset with the same
seed); a tabular agent does not generalise to other layouts, which is what a network would be
for (see sb3_taxi.py for stable-baselines3 on a restrained environment).
"""

from __future__ import annotations

import argparse

import gymnasium
import minigrid  # noqa: F401  (registers the MiniGrid environments)
from minigrid.core.world_object import Door, Goal, Key

import bolt
import bolt.agents
from bolt.gym import RestrainingBoltWrapper

SPEC = """\
fluent has_key, door_open, at_goal;
formula key_door_goal reward 1: F(has_key & F(door_open & F at_goal));
"""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=3000)
    parser.add_argument("--size", type=int, default=5, choices=[5, 6, 8])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    env = gymnasium.make(f"MiniGrid-DoorKey-{args.size}x{args.size}-v0")
    grid_env = env.unwrapped

    def door():
        return next(o for o in grid_env.grid.grid if isinstance(o, Door))

    def label(obs, info):
        cell = grid_env.grid.get(*grid_env.agent_pos)
        return {
            "has_key": isinstance(grid_env.carrying, Key),
            "door_open": door().is_open,
            "at_goal": isinstance(cell, Goal),
        }

    restrained = RestrainingBoltWrapper(env, bolt.Spec(SPEC), label, gamma=0.99)
    size = args.size

    def encode(obs) -> int:
        x, y = grid_env.agent_pos
        key = isinstance(grid_env.carrying, Key)
        return (((x * size + y) * 4 + grid_env.agent_dir) * 2 + key) * 2 + door().is_open

    agent = bolt.agents.QLearning(
        restrained, num_observations=size * size * 16, encode=encode,
        gamma=0.99, epsilon=0.2, epsilon_end=0.01, epsilon_episodes=args.episodes // 2,
        alpha=0.5, seed=args.seed,
    )
    curve = bolt.agents.train(restrained, agent, args.episodes, seed=args.seed, fixed_seed=True)
    reached = sum(row["goal"] for row in curve[-100:])
    result = bolt.agents.evaluate(restrained, agent, seed=args.seed)
    print(f"DoorKey-{size}x{size}, layout of seed {args.seed}: {args.episodes} episodes, "
          f"{curve[-1]['total_steps']} steps; the last 100 training episodes reached the goal "
          f"after key and door {reached} times")
    print(f"greedy policy: {'key, door and goal' if result['goal'] else 'did not finish'} in "
          f"{result['steps']} steps (return {result['reward']:.2f})")


if __name__ == "__main__":
    main()

"""stable-baselines3 on the restrained Taxi: deep RL reads the wrapper's Gymnasium spaces.

    python examples/sb3_taxi.py [--steps 200000] [--algo dqn|ppo]

Needs `pip install stable-baselines3` (which brings torch). The restrained observation is
`Tuple(Discrete(500), MultiDiscrete(DFA sizes))`; stable-baselines3 takes Box, Discrete,
MultiDiscrete, MultiBinary and Dict spaces but not Tuple, so Gymnasium's own
`FlattenObservation` turns it into one one-hot vector (500 + the DFA sizes entries), which an
MLP policy reads. The same bolt, labelling function and spec as examples/taxi_restrained.py.
"""

from __future__ import annotations

import argparse

import gymnasium
from gymnasium.wrappers import FlattenObservation
from stable_baselines3 import DQN, PPO
from stable_baselines3.common.env_checker import check_env

import bolt
from bolt.gym import RestrainingBoltWrapper
from taxi_restrained import SPEC, TAXI_ID, label


def make_env() -> gymnasium.Env:
    restrained = RestrainingBoltWrapper(gymnasium.make(TAXI_ID), bolt.Spec(SPEC), label, gamma=0.99)
    return FlattenObservation(restrained)


def greedy_episode(model, seed: int) -> tuple[float, bool, bool, int]:
    env = make_env()
    obs, _ = env.reset(seed=seed)
    total, steps = 0.0, 0
    while True:
        action, _ = model.predict(obs, deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(int(action))
        total += reward
        steps += 1
        if terminated or truncated:
            restraint = env.env.bolt  # FlattenObservation wraps the RestrainingBoltWrapper
            return total, restraint.accepting, restraint.violated, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200_000)
    parser.add_argument("--algo", choices=["dqn", "ppo"], default="dqn")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    env = make_env()
    check_env(env)  # stable-baselines3's own checker accepts the flattened restrained env
    print("observation space:", env.observation_space)
    if args.algo == "dqn":
        model = DQN("MlpPolicy", env, learning_rate=1e-3, buffer_size=50_000, learning_starts=1_000,
                    exploration_fraction=0.3, target_update_interval=500, gamma=0.99,
                    seed=args.seed, verbose=0)
    else:
        model = PPO("MlpPolicy", env, gamma=0.99, seed=args.seed, verbose=0)
    model.learn(total_timesteps=args.steps)
    results = [greedy_episode(model, 10_000 + i) for i in range(20)]
    delivered = sum(goal and not violated for _, goal, violated, _ in results)
    print(f"{args.algo.upper()} after {args.steps} steps: greedy policy delivers on "
          f"{delivered}/20 fresh episodes without entering the forbidden cell; "
          f"mean return {sum(r for r, *_ in results) / len(results):.1f}")


if __name__ == "__main__":
    main()

"""Taxi-v3 restrained by a bolt: pick the passenger up, then drop them off, and never drive
through the forbidden cell (row 2, column 3), learned by tabular Q-learning (and CRM) over
(taxi state, DFA states), with the learning curve plotted.

    python examples/taxi_restrained.py [--episodes 2000] [--seed 0] [--out taxi_curve.png]

Needs gymnasium and matplotlib (`pip install gymnasium matplotlib`). The bolt's fluents come
from the observation only (the labelling function decodes it), the agent never sees them.
"""

from __future__ import annotations

import argparse

import gymnasium
import numpy as np

import bolt
import bolt.agents
from bolt.gym import RestrainingBoltWrapper

SPEC = """\
// Taxi-v3's passenger: in the taxi, then delivered at the destination; one cell is forbidden.
fluent in_taxi, delivered, forbidden;
formula deliver reward 10: F(in_taxi & X[!] F delivered);
formula avoid reward 0: G !forbidden;
"""
FORBIDDEN = (2, 3)
# Gymnasium >= 1.3 registers Taxi-v3's task as Taxi-v4 (v4 only fixes the optional stochastic
# variants) and refuses v3.
TAXI_ID = "Taxi-v4" if "Taxi-v4" in gymnasium.registry else "Taxi-v3"


def label(obs, info):
    """Taxi's observation is ((row * 5 + col) * 5 + passenger) * 4 + destination; passenger 4
    means in the taxi, and a delivery leaves the passenger at the destination."""
    dest, passenger = obs % 4, (obs // 4) % 5
    row, col = obs // 100, (obs // 20) % 5
    return {
        "in_taxi": passenger == 4,
        "delivered": passenger == dest,
        "forbidden": (row, col) == FORBIDDEN,
    }


def make_env(gamma: float) -> RestrainingBoltWrapper:
    # Taxi charges 1 per step, so without a penalty on violation an agent first learns to end
    # its episodes in the forbidden cell; -20 outweighs that.
    return RestrainingBoltWrapper(
        gymnasium.make(TAXI_ID), bolt.Spec(SPEC), label, gamma=gamma, violation_reward=-20.0
    )


def smooth(values, width):
    values = np.asarray(values, dtype=float)
    if len(values) < width:
        return values
    return np.convolve(values, np.ones(width) / width, mode="valid")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default="taxi_curve.png")
    args = parser.parse_args()
    gamma = 0.99
    curves = {}
    for name, agent_class in [("Q-learning", bolt.agents.QLearning), ("CRM", bolt.agents.CRM)]:
        env = make_env(gamma)
        agent = agent_class(env, gamma=gamma, epsilon=0.1, alpha=0.5, seed=args.seed)
        curve = bolt.agents.train(env, agent, args.episodes, seed=args.seed)
        curves[name] = curve
        wins = [bolt.agents.evaluate(env, agent, seed=10_000 + i) for i in range(100)]
        goals = sum(w["goal"] and not w["violated"] for w in wins)
        steps = np.mean([w["steps"] for w in wins])
        violations = sum(row["violated"] for row in curve)
        print(
            f"{name}: {curve[-1]['total_steps']} training steps; greedy policy delivers on "
            f"{goals}/100 fresh episodes (mean {steps:.1f} steps), "
            f"{violations} training episodes entered the forbidden cell"
        )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4))
    width = 50
    for name, curve in curves.items():
        ax.plot(
            np.arange(width, len(curve) + 1) if len(curve) >= width else np.arange(1, len(curve) + 1),
            smooth([row["reward"] for row in curve], width),
            label=f"{name} (mean of {width} episodes)",
        )
    ax.set_xlabel("training episode")
    ax.set_ylabel("episode return (Taxi reward + bolt reward + shaping)")
    ax.set_title("Taxi-v3 restrained: pick up, then drop off; never cell (2, 3)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"learning curve written to {args.out}")


if __name__ == "__main__":
    main()

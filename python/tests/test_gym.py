"""bolt.gym.RestrainingBoltWrapper: Gymnasium's checker, rewards against a bolt stepped by
hand, and a restrained Taxi learned by tabular Q-learning whose greedy policy reaches the goal."""

from __future__ import annotations

import warnings

import gymnasium
import pytest
from gymnasium.utils.env_checker import check_env

import bolt
import bolt.agents
from bolt.gym import RestrainingBoltWrapper

# Taxi: observation ((row * 5 + col) * 5 + passenger) * 4 + destination; passenger 4 is
# "in the taxi", and a delivery leaves the passenger at the destination.
TAXI = """\
fluent in_taxi, delivered, forbidden;
formula deliver reward 10: F(in_taxi & X[!] F delivered);
formula avoid reward 0: G !forbidden;
"""
FORBIDDEN = (2, 3)
# Taxi-v3's task; Gymnasium >= 1.3 registers it as Taxi-v4 (which only fixes the optional
# stochastic variants) and refuses v3.
TAXI_ID = "Taxi-v4" if "Taxi-v4" in gymnasium.registry else "Taxi-v3"


def taxi_label(obs, info):
    dest, passenger = obs % 4, (obs // 4) % 5
    row, col = obs // 100, (obs // 20) % 5
    return {
        "in_taxi": passenger == 4,
        "delivered": passenger == dest,
        "forbidden": (row, col) == FORBIDDEN,
    }


def taxi(**options):
    # Taxi charges 1 per step: without a penalty on violation, ending the episode in the
    # forbidden cell is what an agent learns first.
    options.setdefault("violation_reward", -20.0)
    return RestrainingBoltWrapper(gymnasium.make(TAXI_ID), bolt.Spec(TAXI), taxi_label, **options)


def test_the_wrapper_passes_gymnasiums_checker():
    env = taxi()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    # The only remark is that the checked environment is a wrapper (of course it is).
    remarks = [str(w.message) for w in caught if "different from the unwrapped" not in str(w.message)]
    assert remarks == []
    lake = RestrainingBoltWrapper(
        gymnasium.make("FrozenLake-v1"), "F goal", lambda obs, info: {"goal": obs == 15}
    )
    check_env(lake, skip_render_check=True)


def test_observations_are_in_the_tuple_space():
    env = taxi()
    space = env.observation_space
    assert isinstance(space, gymnasium.spaces.Tuple)
    assert list(space[1].nvec) == env.bolt.num_states
    obs, _ = env.reset(seed=3)
    assert space.contains(obs)
    for _ in range(20):
        obs, *_ = env.step(env.action_space.sample())
        assert space.contains(obs)


def test_rewards_and_endings_are_the_bolts():
    env = taxi(shaping=True, gamma=0.95)
    reference = bolt.Bolt(bolt.Spec(TAXI), gamma=0.95, violation_reward=-20.0)
    bare = gymnasium.make(TAXI_ID)
    obs, _ = env.reset(seed=11)
    bare.reset(seed=11)
    reference.reset()
    env.action_space.seed(5)
    for _ in range(200):
        action = env.action_space.sample()
        (o, states), reward, terminated, truncated, info = env.step(action)
        o2, r2, t2, u2, info2 = bare.step(action)
        r3, t3, u3, states3 = reference.step(taxi_label(o2, info2), r2, t2, u2)
        assert (o, reward, terminated, truncated) == (o2, r3, t3, u3)
        assert list(states) == list(states3)
        if terminated or truncated:
            break


def test_violation_is_configurable():
    # Going down twice from (0, 3) enters the forbidden cell (2, 3).
    start = ((0 * 5 + 3) * 5 + 0) * 4 + 1
    for terminate in (True, False):
        env = taxi(terminate_on_violation=terminate)
        env.reset(seed=0)
        env.unwrapped.s = start
        env.step(0)
        _, _, terminated, _, _ = env.step(0)
        assert terminated == terminate
        assert env.bolt.violated


@pytest.mark.parametrize("agent_class", [bolt.agents.QLearning, bolt.agents.CRM])
def test_restrained_taxi_is_learned(agent_class):
    # Seed 7: taxi at (3, 0), passenger at Y (4, 0), destination G (0, 4), across the map: half
    # of the shortest routes pass the forbidden cell (2, 3).
    env = taxi(gamma=0.99)
    agent = agent_class(env, gamma=0.99, epsilon=0.1, alpha=0.5, seed=1)
    curve = bolt.agents.train(env, agent, episodes=300, seed=7, fixed_seed=True)
    assert len(curve) == 300
    assert curve[-1]["total_steps"] == sum(row["steps"] for row in curve)
    result = bolt.agents.evaluate(env, agent, seed=7)
    assert result["goal"] and not result["violated"], result


def test_agent_state_is_the_bolts_encoding():
    env = taxi()
    agent = bolt.agents.QLearning(env)
    obs, _ = env.reset(seed=2)
    for _ in range(30):
        assert agent.state(obs) == env.bolt.encode(int(obs[0]), 500)
        obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            obs, _ = env.reset()

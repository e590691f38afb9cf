"""MRP PD baseline and RCS thruster allocation (agents.baselines.mrp)."""

import numpy as np
import pytest

from agents.baselines.registry import make_baseline
from agents.evaluation.rollout import run_episodes
from slosh_gym.allocation import allocate, nnls, rcs_torque_matrix
from slosh_gym.config import load_spacecraft_config

EASY = {"task": "pointing_easy"}


def test_mrp_pd_settles_rigid_spacecraft_to_a_hundredth_of_a_degree():
    metrics, _ = run_episodes(make_baseline("mrp_pd"), "SloshGym/Pointing-v0", list(range(100, 108)), EASY)
    final = [m["final_error_deg"] for m in metrics]
    assert max(final) <= 0.01, final
    assert all(m["final_rate_deg_s"] <= 0.001 for m in metrics)
    assert all(m["success"] and not m["termination"] for m in metrics)


def test_mrp_pd_single_env_matches_vector_env():
    import gymnasium as gym

    pol = make_baseline("mrp_pd")
    env = gym.make("SloshGym/Pointing-v0", **EASY)
    obs, _ = env.reset(seed=100)
    pol.reset(env)
    for _ in range(600):
        obs, _, term, trunc, info = env.step(pol.act(obs, env))
        if term or trunc:
            break
    vec, _ = run_episodes(make_baseline("mrp_pd"), "SloshGym/Pointing-v0", [100], EASY)
    assert info["attitude_error_deg"] == pytest.approx(vec[0]["final_error_deg"], rel=1e-9, abs=1e-12)


def test_nnls_matches_a_brute_force_check():
    rng = np.random.default_rng(0)
    for _ in range(20):
        A = rng.normal(size=(3, 8))
        b = rng.normal(size=3)
        x = nnls(A, b)
        assert (x >= 0).all()
        # KKT: gradient g = A^T (A x - b) >= 0 everywhere, = 0 where x > 0
        g = A.T @ (A @ x - b)
        assert (g >= -1e-8).all()
        assert np.allclose(g[x > 1e-10], 0.0, atol=1e-8)


def test_allocation_is_non_negative_bounded_and_exact_when_feasible():
    cfg = load_spacecraft_config("geo_sat_2000kg")
    rcs = [t for t in cfg.thrusters if t.name.startswith("rcs_")]
    B = rcs_torque_matrix(rcs, np.array([0.0, 0.0, 0.9]))
    rng = np.random.default_rng(1)
    for _ in range(50):
        L = rng.uniform(-3.0, 3.0, 3)  # well inside the ~18 N m couples
        u = allocate(B, L)
        assert (u >= 0).all() and (u <= 1).all()
        assert np.allclose(B @ u, L, atol=1e-8)
    big = allocate(B, np.array([500.0, 0.0, 0.0]))  # infeasible: scaled down along the command
    # the largest +x torque is the roll couple, 2 x 10 N x 0.9 m, with nothing about y and z
    np.testing.assert_allclose(B @ big, [18.0, 0.0, 0.0], rtol=0, atol=1e-12)
    couple = [1.0 if t.name in ("rcs_tx_p1", "rcs_tx_p2") else 0.0 for t in rcs]
    np.testing.assert_allclose(big, couple, rtol=0, atol=1e-12)


def test_thruster_variant_never_commands_negative_throttle_and_settles():
    pol = make_baseline("mrp_pd_thrusters")
    metrics, trajs = run_episodes(pol, "SloshGym/Pointing-v0", [200, 201], {**EASY, "action_mode": "thrusters"},
                                  record=True)
    for tr in trajs:
        throttles = (tr.actions + 1.0) / 2.0
        assert tr.actions.shape[1] == 12
        assert np.nanmin(throttles) >= 0.0 and np.nanmax(throttles) <= 1.0
        assert np.nanmax(throttles) > 0.0  # it does fire
    assert all(m["final_error_deg"] < 0.1 for m in metrics), [m["final_error_deg"] for m in metrics]
    assert all(m["propellant_used_kg"] > 0 for m in metrics)

"""Optional realism (off by default): rate-gyro noise and bias random walk on the observed body
rates, and the agent thrusters' minimum impulse bit. Statistics over many steps within their
stated confidence intervals, determinism under a seed (single env and any row of a batch alike),
the truth untouched by the gyro errors, the MIB's threshold on both sides, and the task keys'
validation."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import slosh_gym  # noqa: F401  (registers the environments)
from slosh_gym.envs import PointingEnv, SpinNutationEnv

SPIN = "SloshGym/SpinNutation-v0"
SIGMA = 0.05  # deg/s per sample
WALK = 0.02  # deg/s per sqrt(s)
STEPS = 3000
Z = 4.0  # two-sided bound of every statistic, in standard errors (a false failure ~6e-5 per check)
IDLE = np.zeros(4, dtype=np.float32)


def rate_errors(env: SpinNutationEnv, seed: int, steps: int) -> np.ndarray:
    """Observed minus true (omega_1, omega_2, omega_3) [deg/s] at reset and after each idle step."""
    obs, _ = env.reset(seed=seed)
    m = env.model.observation
    errors = []
    for _ in range(steps + 1):
        measured = np.concatenate([m.read(obs, "transverse_rate"), m.read(obs, "spin_rate")])
        errors.append(np.degrees(measured - env.spacecraft.omega_BN_B))
        obs, *_ = env.step(IDLE)
    return np.array(errors)


def test_white_gyro_noise_has_zero_mean_the_stated_sigma_and_no_memory() -> None:
    e = rate_errors(SpinNutationEnv(gyro={"noise_deg_s": SIGMA}), seed=3, steps=STEPS)
    n = e.shape[0]
    np.testing.assert_array_less(np.abs(e.mean(axis=0)), Z * SIGMA / math.sqrt(n))
    np.testing.assert_array_less(np.abs(e.std(axis=0) / SIGMA - 1.0), Z / math.sqrt(2 * n))
    lag1 = [np.corrcoef(e[:-1, k], e[1:, k])[0, 1] for k in range(3)]
    np.testing.assert_array_less(np.abs(lag1), Z / math.sqrt(n))
    axes = np.corrcoef(e.T)[np.triu_indices(3, 1)]  # the axes' noises are independent
    np.testing.assert_array_less(np.abs(axes), Z / math.sqrt(n))


def test_white_gyro_noise_is_normal_and_its_axes_are_independent_not_only_uncorrelated() -> None:
    """Each axis's errors follow N(0, sigma) (Kolmogorov-Smirnov; D within its bound for a false
    failure of 6e-5), and the squares are uncorrelated across axes and steps: Box-Muller pairs that
    shared a uniform would give uncorrelated but dependent components."""
    from scipy import stats

    e = rate_errors(SpinNutationEnv(gyro={"noise_deg_s": SIGMA}), seed=5, steps=STEPS)
    n = e.shape[0]
    d_max = math.sqrt(math.log(2.0 / 6e-5) / (2.0 * n))  # P(D > d) <= 2 exp(-2 n d^2)
    for k in range(3):
        assert stats.kstest(e[:, k], "norm", args=(0.0, SIGMA)).statistic < d_max, k
    sq = e**2
    np.testing.assert_array_less(np.abs(np.corrcoef(sq.T)[np.triu_indices(3, 1)]), Z / math.sqrt(n))
    np.testing.assert_array_less(np.abs([np.corrcoef(sq[:-1, k], sq[1:, k])[0, 1] for k in range(3)]),
                                 Z / math.sqrt(n))


def test_gyro_bias_walks_from_zero_in_steps_of_the_stated_sigma() -> None:
    env = SpinNutationEnv(gyro={"bias_walk_deg_s_per_sqrt_s": WALK})
    e = rate_errors(env, seed=4, steps=STEPS)
    np.testing.assert_allclose(e[0], 0.0, atol=5e-5)  # no bias at reset (to the spin rate's float32 ulp)
    steps = np.diff(e, axis=0)
    sigma = WALK * math.sqrt(env.task.control_period)
    n = steps.shape[0]
    np.testing.assert_array_less(np.abs(steps.mean(axis=0)), Z * sigma / math.sqrt(n))
    np.testing.assert_array_less(np.abs(steps.std(axis=0) / sigma - 1.0), Z / math.sqrt(2 * n))
    np.testing.assert_array_less(np.abs([np.corrcoef(steps[:-1, k], steps[1:, k])[0, 1] for k in range(3)]),
                                 Z / math.sqrt(n))


def test_the_nutation_estimate_comes_from_the_noisy_rates() -> None:
    env = SpinNutationEnv(gyro={"noise_deg_s": 1.0})
    obs, _ = env.reset(seed=5)
    m, (i_t, i_3) = env.model.observation, env.model.constants["spin_inertia"][0]
    for _ in range(20):
        obs, *_ = env.step(IDLE)
        w_t, w_3 = m.read(obs, "transverse_rate"), m.read(obs, "spin_rate")[0]
        from_gyros = math.atan2(i_t * math.hypot(*w_t), i_3 * w_3)
        true = env.spacecraft.omega_BN_B
        from_truth = math.atan2(i_t * math.hypot(*true[:2]), i_3 * true[2])
        assert m.read(obs, "nutation_estimate")[0] == pytest.approx(from_gyros, rel=1e-5)
        assert abs(from_gyros - from_truth) > 1e-4  # rad: 1 deg/s of noise moves it by ~0.5 deg at 60-90 rpm


def test_gyro_errors_are_reproducible_per_seed_and_touch_only_the_observation() -> None:
    gyro = {"noise_deg_s": SIGMA, "bias_walk_deg_s_per_sqrt_s": WALK}
    a, b, clean = SpinNutationEnv(gyro=gyro), SpinNutationEnv(gyro=gyro), SpinNutationEnv()
    other = SpinNutationEnv(gyro=gyro)
    obs_a, obs_b, obs_clean = a.reset(seed=7)[0], b.reset(seed=7)[0], clean.reset(seed=7)[0]
    obs_other = other.reset(seed=8)[0]
    for _ in range(50):
        assert np.array_equal(obs_a, obs_b)
        assert not np.array_equal(obs_a[:4], obs_clean[:4])  # rates and nutation estimate
        np.testing.assert_array_equal(a.spacecraft.x, clean.spacecraft.x)  # the same episode, bit for bit
        obs_a, obs_b, obs_clean = a.step(IDLE)[0], b.step(IDLE)[0], clean.step(IDLE)[0]
        obs_other = other.step(IDLE)[0]
    e_a = a.model.observation.read(obs_a, "transverse_rate") - a.spacecraft.omega_BN_B[:2]
    e_other = other.model.observation.read(obs_other, "transverse_rate") - other.spacecraft.omega_BN_B[:2]
    assert not np.allclose(e_a, e_other, atol=1e-6)  # another seed, other noise


def test_a_batch_row_sees_the_gyro_noise_of_the_single_env_with_its_seed() -> None:
    gyro = {"noise_deg_s": SIGMA, "bias_walk_deg_s_per_sqrt_s": WALK}
    batch = gym.make_vec(SPIN, num_envs=3, gyro=gyro)
    singles = [gym.make(SPIN, gyro=gyro) for _ in range(3)]
    obs, _ = batch.reset(seed=[11, 12, 13])
    want = [env.reset(seed=11 + i)[0] for i, env in enumerate(singles)]
    rng = np.random.default_rng(0)
    for _ in range(30):
        np.testing.assert_array_equal(obs, np.stack(want))
        actions = rng.uniform(-1.0, 1.0, (3, 4)).astype(np.float32)
        obs = batch.step(actions)[0]
        want = [env.step(actions[i])[0] for i, env in enumerate(singles)]


def propellant_after(throttle: float, steps: int = 20, **task: object) -> tuple[float, np.ndarray]:
    """Propellant used and the final state after firing the +b2 couple (anc_p1, anc_p2) at
    ``throttle`` for ``steps`` steps from seed 2."""
    env = SpinNutationEnv(**task)
    env.reset(seed=2)
    action = np.array([throttle, throttle, 0.0, 0.0], dtype=np.float32)
    for _ in range(steps):
        info = env.step(action)[4]
    return info["propellant_used_kg"], env.spacecraft.x.copy()


def test_minimum_impulse_bit_suppresses_a_smaller_command_and_passes_a_larger_one_exactly() -> None:
    mib = 0.05  # N s; 10 N x 0.02 s = 0.2 N s at full throttle, thrust x0.95-1.05: throttle 0.25 +- 5 %
    used, x = propellant_after(0.2, minimum_impulse_bit=mib)  # 0.038-0.042 N s
    idle_used, idle_x = propellant_after(0.0)
    assert used == idle_used == 0.0
    np.testing.assert_array_equal(x, idle_x)
    used, x = propellant_after(0.3, minimum_impulse_bit=mib)  # 0.057-0.063 N s
    free_used, free_x = propellant_after(0.3)
    assert used == free_used > 0.0
    np.testing.assert_array_equal(x, free_x)


@pytest.mark.parametrize("overrides,message", [
    ({"gyro": {"noise_deg_s": -0.1}}, r"task\.gyro\.noise_deg_s: must be >= 0 \(got -0\.1\)"),
    ({"gyro": {"bias_walk_deg_s_per_sqrt_s": "x"}}, r"task\.gyro\.bias_walk_deg_s_per_sqrt_s: must be a"),
    ({"gyro": {"noise": 0.1}}, r"task\.gyro: unknown"),
    ({"minimum_impulse_bit": -1.0}, r"task\.minimum_impulse_bit: must be >= 0 \(got -1\.0\)"),
    ({"minimum_impulse_bit": 0.2}, r"task\.minimum_impulse_bit: must be below the impulse of the weakest agent "
                                   r"thruster over one control period \(0\.2 N s"),
])
def test_realism_keys_are_validated_naming_the_field_and_the_constraint(overrides: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        SpinNutationEnv(**overrides)


def test_minimum_impulse_bit_needs_thrusters() -> None:
    with pytest.raises(ValueError, match=r"task\.minimum_impulse_bit: needs an action mode with thrusters "
                                         r"\(got 'torque'\)"):
        PointingEnv(minimum_impulse_bit=0.01)


def test_both_are_off_by_default() -> None:
    task = SpinNutationEnv().task
    assert (task.gyro.noise_deg_s, task.gyro.bias_walk_deg_s_per_sqrt_s, task.minimum_impulse_bit) == (0.0, 0.0, 0.0)

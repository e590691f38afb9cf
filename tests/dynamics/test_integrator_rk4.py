"""The RK4 loop (``integrator.rk4_run``) against closed forms of a rigid body, its stop at the last
finite step, and the batch advance row by row. A hub alone integrates in milliseconds per step
without numba, so these also serve the mutation runs (``benchmarks/mutation.py``)."""

from __future__ import annotations

import numpy as np
import pytest

from slosh_gym.dynamics.integrator import NON_FINITE, OK, rk4_advance_batch, rk4_run
from slosh_gym.spacecraft import Spacecraft

I_HUB = [[400.0, 0.0, 0.0], [0.0, 300.0, 0.0], [0.0, 0.0, 200.0]]  # principal axes along B [kg m^2]
TORQUE_Z = 50.0  # [N m] about the 200 kg m^2 axis


def rigid_hub(omega=(0.0, 0.0, 0.0), sigma=(0.0, 0.0, 0.0), v_BN_N=(0.0, 0.0, 0.0)) -> Spacecraft:
    return Spacecraft({"name": "rigid_hub", "hub": {"mass": 500.0, "r_BcB_B": [0.0, 0.0, 0.0], "I_hub_Bc": I_HUB},
                       "initial_state": {"omega_BN_B": list(omega), "sigma_BN": list(sigma),
                                         "v_BN_N": list(v_BN_N)}})


def spin_up_sigma_z(t: float) -> float:
    """sigma_3 of a body spun up from rest about its principal axis 3 by a constant torque:
    angle L t^2 / (2 I_3), wrapped to (-pi, pi] as the shadow-set switch keeps |sigma| <= 1;
    sigma = tan(angle / 4) about the axis."""
    angle = TORQUE_Z * t * t / (2.0 * I_HUB[2][2])
    return float(np.tan(((angle + np.pi) % (2.0 * np.pi) - np.pi) / 4.0))


def test_spin_up_follows_the_closed_form_with_fourth_order_error_through_a_shadow_switch() -> None:
    """8 s of spin-up turn the body 8 rad (one switch to the shadow set, near 2 pi). omega grows
    linearly, which RK4 integrates exactly; sigma's error falls 2^4 per halving of dt (measured
    14.4 and 15.5, 1.79e-9 at dt = 0.05 s)."""
    duration = 8.0
    errors = {}
    for dt in (0.2, 0.1, 0.05):
        sc = rigid_hub()
        sc.step(dt, int(round(duration / dt)), torque_B=[0.0, 0.0, TORQUE_Z])
        np.testing.assert_allclose(sc.omega_BN_B, [0.0, 0.0, TORQUE_Z / I_HUB[2][2] * duration], rtol=1e-14, atol=0)
        assert sc.sigma_BN[0] == 0.0 and sc.sigma_BN[1] == 0.0
        errors[dt] = abs(sc.sigma_BN[2] - spin_up_sigma_z(duration))
    assert 13.0 <= errors[0.2] / errors[0.1] <= 16.5, errors  # measured 14.4
    assert 14.5 <= errors[0.1] / errors[0.05] <= 16.5, errors  # measured 15.5
    assert errors[0.05] <= 2.5e-9, errors  # measured 1.79e-9


def test_a_tumbling_body_keeps_its_inertial_angular_momentum_through_shadow_switches() -> None:
    """Torque-free tumble about no principal axis: H in N is constant (Euler's equations and the
    MRP kinematics together). 20 s at dt = 0.01 s, three shadow-set switches; the worst relative
    change of H_N, measured 1.4e-11, is held to 5e-11, and the rotational energy to the same."""
    sc = rigid_hub(omega=(0.3, 0.5, -0.7), sigma=(0.1, -0.2, 0.3))
    start = sc.energy_momentum()
    h0, e0 = start["rot_ang_mom_C_N"], start["rot_energy"]
    switches, worst_h, worst_e, sigma = 0, 0.0, 0.0, sc.sigma_BN.copy()
    for _ in range(40):
        sc.step(0.01, 50)
        switches += int(np.linalg.norm(sc.sigma_BN - sigma) > 0.5)
        sigma = sc.sigma_BN.copy()
        assert np.linalg.norm(sigma) <= 1.0
        now = sc.energy_momentum()
        worst_h = max(worst_h, np.abs(now["rot_ang_mom_C_N"] - h0).max() / np.linalg.norm(h0))
        worst_e = max(worst_e, abs(now["rot_energy"] - e0) / e0)
    assert switches == 3
    assert worst_h <= 5e-11, worst_h
    assert worst_e <= 5e-11, worst_e
    assert np.linalg.norm(h0) == pytest.approx(np.linalg.norm(np.diag(I_HUB) * [0.3, 0.5, -0.7]), rel=1e-14)


def coasting(n_steps: int, x: np.ndarray | None = None) -> tuple[int, np.ndarray]:
    """rk4_run over n_steps of 1 s of a hub coasting at 2.5e307 m/s: each step adds 2.5e307 m
    to r_BN_N[0], so 7 steps stay finite (1.75e308) and the 8th overflows."""
    sc = rigid_hub(omega=(0.01, 0.02, 0.03), v_BN_N=(2.5e307, 0.0, 0.0))
    x = sc.x.copy() if x is None else x
    return rk4_run(sc.p, sc.ip, x, sc.u, 1.0, n_steps, sc.scratch), x


# without numba (the mutation runs) the plain-Python floats warn about the overflow these tests provoke
OVERFLOW_WARNING = "ignore:overflow encountered:RuntimeWarning"


@pytest.mark.filterwarnings(OVERFLOW_WARNING)
def test_a_state_that_overflows_stops_the_call_at_its_last_finite_step() -> None:
    status, finite = coasting(7)
    assert status == OK and finite[0] == 1.75e308 and np.all(np.isfinite(finite))
    for n_steps in (8, 12):
        status, x = coasting(n_steps)
        assert status == NON_FINITE
        np.testing.assert_array_equal(x, finite)


@pytest.mark.filterwarnings(OVERFLOW_WARNING)
def test_the_batch_advance_is_rk4_run_row_by_row_with_each_rows_status() -> None:
    rows = [rigid_hub(omega=(0.3, 0.5, -0.7), sigma=(0.1, -0.2, 0.3)),
            rigid_hub(omega=(0.01, 0.02, 0.03), v_BN_N=(2.5e307, 0.0, 0.0)),
            rigid_hub()]
    rows[2].set_inputs(torque_B=[0.0, 0.0, TORQUE_Z])
    P, X, U = (np.stack([getattr(sc, name) for sc in rows]) for name in ("p", "x", "u"))
    S = np.stack([sc.scratch for sc in rows])
    status = np.full(3, -1, dtype=np.int64)
    rk4_advance_batch(P, rows[0].ip, X, U, 1.0, 10, status, S)
    for e, sc in enumerate(rows):
        x = sc.x.copy()
        assert status[e] == rk4_run(sc.p, sc.ip, x, sc.u, 1.0, 10, sc.scratch)
        np.testing.assert_array_equal(X[e], x)
    assert status.tolist() == [OK, NON_FINITE, OK]

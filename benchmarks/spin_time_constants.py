"""Nutation time constants of the ``spin_stage`` preset, uncontrolled (docs/presets.md's table).

Each case builds the preset at a fill fraction, a damping ratio zeta of the ring pendulums
(c = 2 zeta m Omega, at the case's spin rate Omega unless ``c`` is given) and a spin rate; the
pendulums start at rest in B, the body rates at a nutation angle theta0 (between b3 and the
angular momentum about the CoM). It coasts for ``--duration`` s (RK4, ``--dt``), and so does the
same spacecraft with its pendulums locked at rest (the tasks' ``slosh: false``); the fit of
ln(theta) against time by least squares over the samples with theta < 15 deg after the first 10 s: tau = 1 / slope. Fill
changes the bob mass (30 % of the liquid), the bob radius (the ring's radius of gyration) and
the tank's rigid propellant (the other 70 %).

    python benchmarks/spin_time_constants.py                # the table (~1 min)
    python benchmarks/spin_time_constants.py --duration 600
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np

from slosh_gym.config import SpacecraftConfig, load_spacecraft_config
from slosh_gym.dynamics import layout as L
from slosh_gym.dynamics.attitude import mrp_to_dcm
from slosh_gym.envs.core import RPM, rigid_reference
from slosh_gym.slosh_analogy import spinning_ring
from slosh_gym.spacecraft import Spacecraft

MOVING_SHARE = 0.3  # of the main tank's liquid, in the three ring pendulums


def spin_stage(fill: float, zeta: float, spin_rpm: float, damping: float | None = None) -> SpacecraftConfig:
    """The preset at a main-tank fill, pendulum damping ratio (or damping ``c`` [N s/m]) and spin rate."""
    base = load_spacecraft_config("spin_stage")
    main = base.tanks[0]
    liquid = fill * main.capacity
    bob = MOVING_SHARE * liquid / len(base.pendulums)
    c = 2.0 * zeta * bob * spin_rpm * RPM if damping is None else damping
    length = spinning_ring(main.radius, fill).radius_of_gyration
    damping = tuple(tuple(c * e for e in row) for row in np.eye(3))
    pendulums = tuple(replace(pc, mass=bob, length=length, damping=damping) for pc in base.pendulums)
    tanks = (replace(main, propellant_mass=liquid - len(pendulums) * bob), *base.tanks[1:])
    return base.with_(tanks=tanks, pendulums=pendulums)


def nutation_deg(sc: Spacecraft) -> float:
    """Angle between b3 and the angular momentum about the system CoM [deg]."""
    h_n = sc.energy_momentum()["rot_ang_mom_C_N"]
    h_b = np.array(mrp_to_dcm(tuple(sc.sigma_BN))).reshape(3, 3) @ h_n
    return math.degrees(math.atan2(math.hypot(h_b[0], h_b[1]), h_b[2]))


def start(sc: Spacecraft, spin_rpm: float, theta0_deg: float) -> None:
    """Spin about b3 at spin_rpm with the transverse rate that puts H at theta0 from b3 (about the CoM);
    the pendulums are at rest in B as the preset configures them."""
    i_c = sc.mass_properties()["I_sc_C"]
    spin = spin_rpm * RPM
    transverse = i_c[2, 2] * spin * math.tan(math.radians(theta0_deg)) / i_c[0, 0]
    sc.x[L.X_OMEGA_BN_B:L.X_OMEGA_BN_B + 3] = transverse, 0.0, spin


def time_constant(cfg: SpacecraftConfig, spin_rpm: float, duration: float, dt: float,
                  theta0_deg: float = 2.0) -> tuple[float, float, float]:
    """(tau [s], final nutation [deg], rigid reference's largest nutation change [deg])."""
    runs = []
    for vehicle in (cfg, rigid_reference(cfg)):
        sc = Spacecraft(vehicle)
        start(sc, spin_rpm, theta0_deg)
        n = round(1.0 / dt)
        t, theta = [0.0], [nutation_deg(sc)]
        for _ in range(round(duration)):
            sc.step(dt, n)
            t.append(sc.time)
            theta.append(nutation_deg(sc))
        runs.append((np.array(t), np.array(theta)))
    (t, theta), (_, theta_rigid) = runs
    fit = (t >= 10.0) & (theta < 15.0)
    slope = np.polyfit(t[fit], np.log(theta[fit]), 1)[0]
    return 1.0 / slope, float(theta[-1]), float(np.abs(theta_rigid - theta_rigid[0]).max())


CASES = (  # (what varies, fill, zeta, spin [rpm], damping c [N s/m] or None)
    *(("zeta", 0.65, z, 60.0, None) for z in (0.005, 0.01, 0.02, 0.05, 0.1, 0.2)),
    *(("fill", f, 0.02, 60.0, None) for f in (0.2, 0.35, 0.5, 0.8, 0.9)),
    *(("spin, fixed zeta", 0.65, 0.02, s, None) for s in (30.0, 45.0, 80.0, 100.0)),
    *(("spin, fixed c", 0.65, 0.02, s, 9.837) for s in (30.0, 100.0)),
)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--duration", type=float, default=300.0, help="coast per case [s] (default 300)")
    p.add_argument("--dt", type=float, default=0.005, help="RK4 step [s] (default 0.005)")
    args = p.parse_args()
    print("| varies | fill | zeta | spin [rpm] | c [N s/m] | tau [s] | tau Omega [rad] | nutation at end [deg] "
          "| rigid: max change [deg] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    began = time.perf_counter()
    for varies, fill, zeta, spin, c in CASES:
        cfg = spin_stage(fill, zeta, spin, c)
        tau, end, drift = time_constant(cfg, spin, args.duration, args.dt)
        c_used = cfg.pendulums[0].damping[0][0]
        print(f"| {varies} | {fill} | {'-' if c is not None else zeta} | {spin:g} | {c_used:.3f} | {tau:.0f} "
              f"| {tau * spin * RPM:.0f} | {end:.2f} | {drift:.1e} |", flush=True)
    print(f"\n{len(CASES)} cases of {args.duration:g} s at dt {args.dt} s, theta0 2 deg "
          f"({time.perf_counter() - began:.0f} s)")


if __name__ == "__main__":
    main()

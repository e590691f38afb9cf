"""``slosh-gym validate``: run slosh_gym and Basilisk 2.12 on the same scenario and print how well
they agree (max absolute and relative difference per compared quantity).

Needs Basilisk: ``pip install 'slosh-gym[validate]'``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from dataclasses import replace

DESCRIPTION = """\
Cross-validate slosh_gym against Basilisk 2.12 (the reference implementation of the slosh and
depleting-tank memos). The same spacecraft config is translated into Basilisk's spacecraft,
sphericalPendulum, linearSpringMassDamper, fuelTank, reactionWheelStateEffector and thruster
objects; both simulators integrate it with fixed-step
RK4 at the same step, and the table lists, per quantity, the largest absolute difference, the
largest magnitude of Basilisk's value ("scale") and their ratio ("max rel diff"):

  attitude [BN] (the DCM, not MRPs), omega_BN_B, r_BN_N, v_BN_N;
  l[j], l'[j]: each slosh mass's position / body-frame velocity relative to its hinge, in B;
  rho[j], rhoDot[j]: each spring slosh mass's displacement and rate; Omega[k]: wheel speeds;
  propellant[tank], slosh_mass[j];
  orb_energy, rot_energy, orb_ang_mom_N, rot_ang_mom_C_N against Basilisk's totOrbEnergy,
  totRotEnergy, totOrbAngMomPntN_N, totRotAngMomPntC_N.

A row above the target passes only where a documented difference explains that row and the
row stays within the size documented for it (built-in scenarios; see docs/validation.md:
emptying-tank inertia, fully coupled mass-flow terms, anisotropic damping across frame resets).
With --config the documented differences the config triggers are named next to the rows, but
exempt nothing (their size depends on the config; --derivatives checks them at the level of the
equations of motion). Exit status: 0 when every row passes, 1 otherwise, 2 on bad input or no
Basilisk.
"""

EPILOG = """\
examples:
  slosh-gym validate                               all built-in scenarios (~1 min)
  slosh-gym validate --scenario memo_undamped_dt1e-2 tank_emptying_update_only
  slosh-gym validate --list
  slosh-gym validate --config my_sc.yaml --duration 20 --dt 0.01 --throttle 1 0.5 --json out.json
  slosh-gym validate --config memo_test_case --duration 10 --dt 0.001 --derivatives
"""


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="slosh-gym validate", description=DESCRIPTION, epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--list", action="store_true", help="list the built-in scenarios and exit")
    p.add_argument("--scenario", nargs="+", metavar="NAME",
                   help="run only these built-in scenarios (default: all of them)")
    p.add_argument("--config", metavar="PATH",
                   help="your own spacecraft: a YAML file or preset name (docs/spacecraft_schema.md)")
    p.add_argument("--duration", type=float, metavar="S", help="with --config: simulated time [s]")
    p.add_argument("--dt", type=float, metavar="DT", help="with --config: RK4 step of both simulators [s]")
    p.add_argument("--throttle", type=float, nargs="+", metavar="U",
                   help="with --config: one constant throttle in [0, 1] per thruster, held from t = 0 "
                        "(default: all 0)")
    p.add_argument("--wheel-torque", type=float, nargs="+", metavar="TQ",
                   help="with --config: one constant motor torque command [N m] per reaction wheel, held from "
                        "t = 0 (default: all 0)")
    p.add_argument("--jet-terms", choices=("auto", "on", "off"), default="auto",
                   help="with --config: Basilisk thrusters' own jet-damping/Coriolis terms (THRSimConfig."
                        "updateOnly); auto follows the config's depletion mode")
    p.add_argument("--damping-fixed-in-body", action="store_true",
                   help="with --config: rewrite Basilisk's D after each frame reset so the physical damping "
                        "stays fixed in B as in slosh_gym (isolates that documented difference)")
    p.add_argument("--target", type=float, default=None,
                   help="with --config: relative agreement target (default 1e-9 without tanks, else 1e-8)")
    p.add_argument("--record-every", type=int, default=None, metavar="N",
                   help="compare every N-th step (default: every step; all steps are integrated)")
    p.add_argument("--derivatives", action="store_true",
                   help="also compare both equations of motion at slosh_gym's states (t = 0, T/2, T): raw, "
                        "and after adding the documented difference terms where they are decomposed")
    p.add_argument("--json", metavar="OUT", help="also write the tables to this JSON file")
    p.add_argument("--markdown", action="store_true", help="print markdown tables (as in docs/validation.md)")
    return p


def _derivative_report(cfg, dt: float, duration: float, throttle, options) -> str:
    import numpy as np

    from slosh_gym.validation.derivatives import derivative_check, derivative_mismatch

    times = [0.0, round(duration / 2 / dt) * dt, duration]
    try:
        samples = derivative_check(cfg, dt, throttle, times, options=options, documented=True)
        documented = True
    except ValueError:
        samples = derivative_check(cfg, dt, throttle, times, options=options, documented=False)
        documented = False
    lines = ["  equations of motion at slosh_gym's states (max |diff| / max |slosh_gym| per block):"]
    for smp in samples:
        raw = derivative_mismatch(smp.basilisk, smp.ours)
        lines.append(f"    t = {smp.t:7.3f} s  raw: " + "  ".join(f"{k} {v:.1e}" for k, v in raw.items()))
        if documented and smp.documented is not None:
            doc = derivative_mismatch(smp.documented, smp.ours)
            lines.append("                 + documented terms: " + "  ".join(f"{k} {v:.1e}" for k, v in doc.items()))
        mp = smp.mass_props
        d_i = float(np.max(np.abs(mp["dI_B"][1] - mp["dI_B"][0])))
        lines.append(f"                 mass props: |dm| {abs(mp['mass'][0] - mp['mass'][1]):.1e}  "
                     f"|dc_B| {float(np.max(np.abs(mp['c_B'][0] - mp['c_B'][1]))):.1e}  "
                     f"|dI_B - documented| {d_i:.1e}")
    if not documented:
        lines.append("    (a fully coupled emptying tank: the differences are not decomposed into terms)")
    return "\n".join(lines)


def _emit(cmp, markdown: bool) -> None:
    from slosh_gym.validation.compare import format_markdown, format_table

    if markdown:
        print(f"### {cmp.scenario}\n\n{cmp.description}; {cmp.duration:g} s at dt = {cmp.dt:g} s, "
              f"{cmp.samples} samples, target {cmp.target:.0e}.\n")
        print(format_markdown(cmp))
        print()
    else:
        print(format_table(cmp))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``slosh-gym validate``; returns the exit status."""
    parser = _parser()
    args = parser.parse_args(list(argv) if argv is not None else None)

    from slosh_gym.validation import scenarios as S

    if args.list:
        for s in S.scenarios():
            print(f"{s.name:40s} {s.duration:5g} s  dt {s.dt:g}  {s.description}")
        return 0
    custom = ("duration", "dt", "throttle", "wheel_torque", "target")
    if args.config is None and any(getattr(args, k) is not None for k in custom):
        parser.error("--duration/--dt/--throttle/--wheel-torque/--target need --config")
    if args.config is not None and (args.duration is None or args.dt is None):
        parser.error("--config needs --duration and --dt")
    if args.config is not None and args.scenario:
        parser.error("use either --config or --scenario")

    try:
        from slosh_gym.validation.basilisk import BasiliskOptions, require_basilisk
        from slosh_gym.validation.run import known_differences, validate, validate_scenario

        require_basilisk()
    except ImportError as exc:
        print(f"slosh-gym validate: {exc}", file=sys.stderr)
        return 2

    from slosh_gym.config import load_spacecraft_config
    from slosh_gym.validation.compare import save_json

    results = []
    ok = True
    try:
        if args.config is not None:
            cfg = load_spacecraft_config(args.config)
            throttle = args.throttle if args.throttle is not None else [0.0] * len(cfg.thrusters)
            if len(throttle) != len(cfg.thrusters):
                parser.error(f"--throttle: need {len(cfg.thrusters)} values (one per thruster)")
            wheel_torque = args.wheel_torque if args.wheel_torque is not None else [0.0] * len(cfg.reaction_wheels)
            if len(wheel_torque) != len(cfg.reaction_wheels):
                parser.error(f"--wheel-torque: need {len(cfg.reaction_wheels)} values (one per reaction wheel)")
            jets = {"auto": None, "on": True, "off": False}[args.jet_terms]
            options = BasiliskOptions(thruster_jet_terms=jets, damping_fixed_in_body=args.damping_fixed_in_body)
            target = args.target if args.target is not None else (1e-8 if cfg.tanks or cfg.thrusters else 1e-9)
            t0 = time.perf_counter()
            cmp = validate(cfg, args.dt, args.duration, throttle, name=cfg.name,
                           description=cfg.description or str(args.config), target=target,
                           record_every=args.record_every or 1, options=options,
                           notes=known_differences(cfg, throttle, options, args.duration),
                           wheel_torque=wheel_torque)
            _emit(cmp, args.markdown)
            if args.derivatives:
                print(_derivative_report(cfg, args.dt, args.duration, throttle, options))
            print(f"  [{time.perf_counter() - t0:.1f} s]\n")
            results.append(cmp)
            ok = cmp.passed()
        else:
            chosen = S.scenarios()
            if args.scenario:
                names = {s.name for s in chosen}
                unknown = sorted(set(args.scenario) - names)
                if unknown:
                    parser.error(f"--scenario: unknown {unknown}; see --list")
                chosen = [s for s in chosen if s.name in args.scenario]
            for s in chosen:
                t0 = time.perf_counter()
                if args.record_every:
                    s = replace(s, record_every=args.record_every)
                cmp = replace(validate_scenario(s), exemptions=s.exemptions)
                _emit(cmp, args.markdown)
                if args.derivatives:
                    opts = BasiliskOptions(thruster_jet_terms=s.basilisk_thruster_jet_terms)
                    print(_derivative_report(s.config, s.dt, s.duration, s.throttle or None, opts))
                print(f"  [{time.perf_counter() - t0:.1f} s]\n")
                results.append(cmp)
                ok = ok and cmp.passed()
    except ValueError as exc:
        print(f"slosh-gym validate: {exc}", file=sys.stderr)
        return 2
    if args.json:
        save_json(results, args.json)
        print(f"wrote {args.json}")
    failed = [(c, r, why) for c in results for r, why in c.failures()]
    if failed:
        print("rows that fail (above target and not within a documented difference's size):")
        for c, r, why in failed:
            print(f"  {c.scenario}: {r.quantity} {r.max_rel:.2e}: {why}")
    print(verdict(results, ok))
    return 0 if ok else 1


def verdict(results: list, ok: bool) -> str:
    """The closing line: how many scenarios agree with Basilisk within their targets."""
    passed = sum(c.passed() for c in results)
    word = "PASS" if ok else "FAIL"
    return f"validate: {word}: {passed} of {len(results)} scenario(s) agree with Basilisk within their targets"


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

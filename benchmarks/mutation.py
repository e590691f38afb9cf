"""Mutation testing of the modules where the project's claims live (cosmic-ray, ``pip install -e .[mutation]``).

Each scoped module is mutated on its own, one mutant at a time, against only the test files that
cover it (``SCOPES``): the whole suite per mutant would take minutes. A mutant is *killed* when
those tests fail or time out, *survives* when they pass; a survivor the tests cannot catch because
it changes no behaviour is listed with its reason in ``mutation_equivalent.yaml`` beside this script
and counted apart. The score is killed / (killed + survived that are not equivalent).

numba (``SCOPES[...].jit``): the source-hash cache guard (``slosh_gym.dynamics._cache_guard``)
drops every kernel's cache when any file of ``slosh_gym/envs`` or the core changes, so a mutant of
``envs/observation.py`` would recompile all kernels (minutes). Hence:

- ``"cached"``: the module has no compiled code (stats, run_files, observation, randomization).
  The runs use one cache folder (``NUMBA_CACHE_DIR``, which makes the guard step aside) warmed
  by the unmutated run; every mutant loads the kernels from it.
- ``"off"``: compiled code (the allocator's simplex, the dynamics, which inline each other so
  that numba's cache could serve a stale copy of a mutated file): ``NUMBA_DISABLE_JIT=1`` runs
  the same functions as plain Python, so each mutant is tested on its own source, in the same
  IEEE double arithmetic. Only covering tests that pass that way are listed (the unmutated run
  is checked first).
- ``"fresh"``: compiled code of ``slosh_gym/envs`` that needs numba (record arrays in
  ``envs/kernels.py``): every mutant recompiles the env kernels in a cache folder of its own. That
  folder starts with the compiled core and allocator of the unmutated run (``BELOW_ENVS``): the
  layers contract (``pyproject.toml``) forbids them to import ``slosh_gym.envs``, so no mutant of
  it can make their cache stale, and keeping it cuts a mutant's run by about 70 s here.

The mutants are made in a copy of the working tree (``benchmarks/.mutation/tree``, or
``tree-<revision>`` with ``--revision``), refreshed at every run, never in the checkout itself:
an interrupted run leaves no mutant behind, and the checkout can be tested while a run goes on.
A scope's test files that the tree lacks (an older ``--revision``, before they were written) are
left out and named: that revision's score with the tests it had.

Results are kept in ``benchmarks/.mutation/<module>.sqlite`` (cosmic-ray's session format; a
rerun resumes, ``--retest`` runs the survivors again after tests were added, ``--fresh`` starts
over; a changed module source needs ``--fresh``).

    python benchmarks/mutation.py --list
    nice -n 10 python benchmarks/mutation.py --module allocation
    nice -n 10 python benchmarks/mutation.py --module kernels --max-mutants 40   # a sample
    python benchmarks/mutation.py --report                                       # scores, survivors
"""

from __future__ import annotations

import argparse
import hashlib
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path

import yaml
from attrs import evolve

try:
    from cosmic_ray.commands.init import init as init_session
    from cosmic_ray.mutating import mutate_and_test
    from cosmic_ray.work_db import WorkDB
    from cosmic_ray.work_item import TestOutcome, WorkItem, WorkResult
except ImportError:  # pragma: no cover - the optional extra
    sys.exit("benchmarks/mutation.py needs cosmic-ray: pip install 'cosmic-ray>=8.7,<9' (extra 'mutation')")

ROOT = Path(__file__).resolve().parent.parent
STATE = ROOT / "benchmarks" / ".mutation"
EQUIVALENT_FILE = ROOT / "benchmarks" / "mutation_equivalent.yaml"
# Operators left out: removing ``@jit`` changes only the speed; replacements with or of ``// % **``,
# the bitwise and shift operators and ``~`` fail at once on floats (a test run each for nothing).
EXCLUDED_OPERATORS = re.compile(r"core/(RemoveDecorator|ReplaceBinaryOperator_\w*(FloorDiv|Mod|Pow|LShift|RShift|BitOr"
                                r"|BitAnd|BitXor)\w*|ReplaceUnaryOperator_\w*Invert\w*)$")
TIMEOUT_FACTOR = 3.0  # a mutant's tests may take this many times the unmutated run (+ 30 s) before it counts as killed


@dataclass(frozen=True)
class Scope:
    """One mutated module, the test files that cover it and how numba is run (module doc)."""

    module: str
    tests: tuple[str, ...]
    jit: str  # "cached", "off" or "fresh"


# the packages whose compiled code cannot depend on slosh_gym/envs: the layers contract in pyproject.toml puts
# them below it (the physics and the allocator), so a "fresh" scope keeps their warmed cache for every mutant
BELOW_ENVS = ("slosh_gym", "slosh_gym/dynamics")
# the independent checks of the assembled equations: the direct mass-matrix solve and the Basilisk-free
# reference model of the fully coupled terms
CORE_TESTS = ("tests/dynamics/test_direct_solve.py", "tests/validation/test_validation_without_basilisk.py")
# the propellant's mass properties as the spacecraft carries them (model ids from the layout arrays)
TANK_TESTS = ("tests/dynamics/test_tank_propellant_inertia.py",)
# the covering tests that integrate (RK4 steps, frame resets, burnout, each effector against a law or a
# closed form) and take seconds, not minutes, without numba
STEPPING_TESTS = ("tests/dynamics/test_integrator_rk4.py", "tests/dynamics/test_rigid_hub_offset_com.py",
                  "tests/dynamics/test_pendulum_energy_balance.py", "tests/dynamics/test_spring_mass_energy_balance.py",
                  "tests/dynamics/test_reaction_wheel_closed_forms.py",
                  "tests/dynamics/test_burnout_rests_spring_masses.py",
                  "tests/dynamics/test_spring_mass_origin_independence.py", *TANK_TESTS,
                  "tests/dynamics/test_diagnostics_coupled.py",
                  "tests/dynamics/test_conservation.py::test_slosh_position_and_velocity_are_continuous_across_a_reset",
                  "tests/dynamics/test_burn.py::test_fuel_used_is_exact_when_burnout_falls_inside_a_step",
                  "tests/dynamics/test_burn.py::test_thrust_accelerates_the_centre_of_mass_by_f_over_m")
SCOPES: dict[str, Scope] = {
    "allocation": Scope("slosh_gym/allocation.py",
                        ("tests/dynamics/test_allocation.py",
                         "tests/agents/test_agents_baselines.py::test_nnls_matches_a_brute_force_check",
                         "tests/agents/test_agents_baselines.py::"
                         "test_allocation_is_non_negative_bounded_and_exact_when_feasible"),
                        "off"),
    "stats": Scope("agents/evaluation/stats.py", ("tests/agents/test_agents_comparison.py",), "cached"),
    "run_files": Scope("agents/runs/run_files.py", ("tests/agents/test_run_safety.py",), "cached"),
    # test_observation_history.py trains PPO (minutes per mutant): left out
    "observation": Scope("slosh_gym/envs/observation.py", ("tests/envs/test_envs_observation.py",), "cached"),
    "randomization": Scope("slosh_gym/envs/randomization.py", ("tests/envs/test_envs_config.py",), "cached"),
    # with the tests of a few seconds of desaturation (its saturation and vector-env ones take 30 and 11 s), the
    # manoeuvre ramps and their observed rate, the spin task's nutation estimate and a diverging step
    "kernels": Scope("slosh_gym/envs/kernels.py",
                     ("tests/envs/test_envs_pointing.py", "tests/envs/test_envs_observation.py",
                      "tests/envs/test_rigid_replay.py",
                      *(f"tests/envs/test_envs_desaturation.py::{name}" for name in (
                          "test_desaturation_keeps_the_wheels_below_their_limit_and_holds_attitude",
                          "test_desaturation_propellant_is_drained_from_the_tanks",
                          "test_no_propellant_below_the_start_threshold",
                          "test_desaturation_never_fires_the_burn_engine")),
                      "tests/envs/test_envs_steering.py::test_commanded_direction_steps_by_the_manoeuvre_angles_at_their_times",
                      "tests/envs/test_envs_steering.py::test_manoeuvre_metrics_score_each_step_separately",
                      "tests/envs/test_envs_spin.py::test_the_drawn_nutation_and_phase_are_exact_and_the_estimate_close",
                      "tests/envs/test_envs_pitch_program.py::test_ramp_turns_the_command_at_its_rate_and_observes_that_rate",
                      "tests/envs/test_envs_step.py::test_a_diverging_state_raises_dynamics_diverged",
                      # the delta-V's every component, the engine's own tank running dry, the batch's step
                      "tests/envs/test_envs_burn.py::"
                      "test_the_delta_v_direction_error_is_the_angle_of_the_whole_com_velocity_change_from_the_command",
                      "tests/envs/test_envs_burn.py::test_the_burn_ends_when_the_engines_own_tank_runs_dry",
                      "tests/envs/test_envs_vector.py::test_disabled_autoreset_resets_by_mask_like_sync_vector_env",
                      "tests/envs/test_envs_serial.py"),  # a batch of 64 steps in parallel (kernels.step_batch)
                     "fresh"),
    # the helpers the kernels inline, split out of kernels.py after its sample above (not run yet)
    "actuation": Scope("slosh_gym/envs/actuation.py",
                       ("tests/envs/test_action_table.py", "tests/envs/test_envs_rcs_torque.py",
                        "tests/envs/test_envs_realism.py"), "fresh"),
    "guidance": Scope("slosh_gym/envs/guidance.py",
                      ("tests/envs/test_envs_steering.py", "tests/envs/test_envs_pitch_program.py"), "fresh"),
    "sensing": Scope("slosh_gym/envs/sensing.py", ("tests/envs/test_gyro_noise_stream.py",
                                                   "tests/envs/test_envs_realism.py"), "fresh"),
    "desaturation": Scope("slosh_gym/envs/desaturation.py", ("tests/envs/test_envs_desaturation.py",), "fresh"),
    "integrator": Scope("slosh_gym/dynamics/integrator.py", STEPPING_TESTS, "off"),
    "attitude": Scope("slosh_gym/dynamics/attitude.py", CORE_TESTS + STEPPING_TESTS, "off"),
    "hub": Scope("slosh_gym/dynamics/hub.py", CORE_TESTS + STEPPING_TESTS, "off"),
    "moving_mass": Scope("slosh_gym/dynamics/moving_mass.py", CORE_TESTS + STEPPING_TESTS, "off"),
    "tank": Scope("slosh_gym/dynamics/tank.py", CORE_TESTS + STEPPING_TESTS, "off"),
    "tank_models": Scope("slosh_gym/dynamics/tank_models.py", ("tests/dynamics/test_tank_models.py", *TANK_TESTS),
                         "off"),
    "spring_mass": Scope("slosh_gym/dynamics/spring_mass.py",
                         ("tests/dynamics/test_spring_mass_energy_balance.py",
                          "tests/dynamics/test_spring_mass_origin_independence.py",
                          "tests/dynamics/test_burnout_rests_spring_masses.py", "tests/dynamics/test_spring_mass.py"),
                         "off"),
    "reaction_wheel": Scope("slosh_gym/dynamics/reaction_wheel.py",
                            ("tests/dynamics/test_reaction_wheel_closed_forms.py",
                             "tests/dynamics/test_reaction_wheels.py"), "off"),
    "thruster": Scope("slosh_gym/dynamics/thruster.py",
                      ("tests/validation/test_validation_without_basilisk.py",
                       "tests/dynamics/test_burn.py::test_thrust_accelerates_the_centre_of_mass_by_f_over_m",
                       "tests/dynamics/test_burn.py::test_the_velocity_at_burnout_is_the_rocket_equations",
                       "tests/dynamics/test_burn.py::test_a_thruster_adds_no_state_and_no_scratch_only_its_throttle",
                       "tests/dynamics/test_burn.py::test_fully_coupled_and_update_only_differ_by_the_depletion_terms",
                       "tests/dynamics/test_burn.py::"
                       "test_the_nozzles_jet_damping_is_mdot_area_over_4_pi_across_and_2_pi_along_the_thrust",
                       "tests/dynamics/test_allocation.py::test_the_allocators_propellant_cost_is_what_the_dynamics_burn"),
                      "off"),
    "pendulum": Scope("slosh_gym/dynamics/pendulum.py", CORE_TESTS + STEPPING_TESTS, "off"),
    # the shared propellant logic (flow shares, burnout, feed-line torque) and the generated per-type loops,
    # both moved out of equations.py by the effector plug-in; the burn's exact burnout and rocket equation
    "propellant": Scope("slosh_gym/dynamics/propellant.py",
                        (*CORE_TESTS, *STEPPING_TESTS,
                         "tests/dynamics/test_burn.py::test_the_velocity_at_burnout_is_the_rocket_equations"), "off"),
    "assembly": Scope("slosh_gym/dynamics/assembly.py", CORE_TESTS + STEPPING_TESTS, "off"),
    "vec3": Scope("slosh_gym/dynamics/vec3.py", CORE_TESTS + STEPPING_TESTS, "off"),
    "equations": Scope("slosh_gym/dynamics/equations.py",
                       (*CORE_TESTS, *STEPPING_TESTS, "tests/dynamics/test_fed_mass_points.py"), "off"),
}


def test_command(scope: Scope) -> str:
    """The pytest run of the scope's tests: stop at the first failure, no random order, no cache."""
    return " ".join([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:randomly", "-p", "no:cacheprovider",
                     *scope.tests])


def _git(*args: str) -> bytes:
    return subprocess.run(["git", *args], cwd=ROOT, check=True, capture_output=True).stdout


def tree_for(revision: str | None) -> Path:
    """The folder where the checkout's (or ``revision``'s) copy is mutated."""
    return STATE / ("tree" if revision is None else f"tree-{revision}")


def refresh_tree(revision: str | None = None) -> None:
    """Make ``tree_for(revision)`` a copy of the checkout's tracked and unignored files, or of ``revision``'s files.
    Only files whose content differs are written (so numba's cache, keyed on a file's time
    stamp, stays valid for the others, and a mutant left by an interrupted run is undone);
    files that are not in the source any more are removed. Symbolic links (``slosh_gym/configs``)
    are made as links with the same target."""
    if revision is None:
        names = _git("ls-files", "-co", "--exclude-standard").decode().splitlines()
        links = {Path(f): os.readlink(ROOT / f) for f in names if (ROOT / f).is_symlink()}
        wanted = {Path(f): (ROOT / f).read_bytes for f in names if (ROOT / f).is_file() and Path(f) not in links}
    else:
        entries = [line.split("\t", 1) for line in _git("ls-tree", "-r", revision).decode().splitlines()]
        links = {Path(f): _git("show", f"{revision}:{f}").decode() for mode, f in entries if mode.startswith("120000")}
        wanted = {Path(f): (lambda f=f: _git("show", f"{revision}:{f}")) for _, f in entries if Path(f) not in links}
    tree = tree_for(revision)
    for rel, target in links.items():
        link = tree / rel
        if link.is_symlink() and os.readlink(link) == target:
            continue
        if link.is_dir() and not link.is_symlink():
            shutil.rmtree(link)
        elif link.exists() or link.is_symlink():
            link.unlink()
        link.parent.mkdir(parents=True, exist_ok=True)
        link.symlink_to(target)
    if tree.exists():
        for path in tree.rglob("*"):
            rel = path.relative_to(tree)
            if path.is_file() and "__pycache__" not in rel.parts and rel not in wanted:
                path.unlink()
    for rel, content in wanted.items():
        target, data = tree / rel, content()
        if not target.exists() or target.read_bytes() != data:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)


def _environment(scope: Scope, numba_cache: Path, tree: Path) -> None:
    """Set this process's environment (inherited by the test runs) for the scope's numba mode."""
    os.environ["PYTHONPATH"] = os.pathsep.join([str(tree), *filter(None, [os.environ.get("PYTHONPATH")])])
    os.environ["NUMBA_CACHE_DIR"] = str(numba_cache)
    if scope.jit == "off":
        os.environ["NUMBA_DISABLE_JIT"] = "1"
    else:
        os.environ.pop("NUMBA_DISABLE_JIT", None)


def _source_hash(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _position(item: WorkItem) -> tuple:
    m = item.mutations[0]
    return (tuple(m.start_pos), m.operator_name, m.occurrence)


def _open_session(name: str, scope: Scope, fresh: bool, tree: Path) -> WorkDB:
    """The scope's session, created (every mutant pending) when missing, stale or ``fresh``."""
    STATE.mkdir(parents=True, exist_ok=True)
    db_path, stamp = STATE / f"{name}.sqlite", STATE / f"{name}.sha256"
    current = _source_hash(tree / scope.module)
    if db_path.exists() and not fresh and stamp.exists() and stamp.read_text() != current:
        sys.exit(f"{scope.module} changed since its session was made: rerun with --fresh")
    db = WorkDB(str(db_path), WorkDB.Mode.create)
    if fresh or db.num_work_items == 0:
        init_session([Path(scope.module)], db, {})  # relative: the same session serves every tree
        stamp.write_text(current)
    return db


def _changed_lines(diff: str) -> tuple[str, str]:
    """(original, mutated) source of a one-mutant diff, each line stripped and joined by ' / '."""
    body = [line for line in diff.splitlines() if not line.startswith(("---", "+++", "@@"))]
    old = " / ".join(line[1:].strip() for line in body if line.startswith("-"))
    new = " / ".join(line[1:].strip() for line in body if line.startswith("+"))
    return old, new


def load_equivalent() -> dict[str, list[dict]]:
    """Module name -> its equivalent mutants (operator, original, mutated, reason)."""
    if not EQUIVALENT_FILE.exists():
        return {}
    data = yaml.safe_load(EQUIVALENT_FILE.read_text()) or {}
    for name, entries in data.items():
        for entry in entries:
            missing = {"operator", "original", "mutated", "reason"} - set(entry)
            if missing:
                raise ValueError(f"{EQUIVALENT_FILE.name}: {name} entry {entry!r} lacks {sorted(missing)}")
    return data


def is_equivalent(item: WorkItem, result: WorkResult, entries: Iterable[dict]) -> str | None:
    """The reason the mutant is listed as equivalent, or None. An entry matches by operator and
    changed source; one with a ``line`` only the mutant on that line (a line repeated in the module)."""
    mutation = item.mutations[0]
    old, new = _changed_lines(result.diff or "")
    for entry in entries:
        if (entry["operator"] == mutation.operator_name and entry["original"] == old and entry["mutated"] == new
                and entry.get("line", mutation.start_pos[0]) == mutation.start_pos[0]):
            return entry["reason"]
    return None


def numba_cache_folder(package: Path) -> str:
    """The folder under ``NUMBA_CACHE_DIR`` where numba keeps the functions of the files in
    ``package``: the directory's name and the SHA-1 of its absolute path (numba's cache locator
    for a user-provided cache directory)."""
    path = str(package.resolve())
    return f"{package.resolve().name}_{hashlib.sha1(path.encode()).hexdigest()}"


def _test(scope: Scope, mutations: tuple, timeout: float, core_cache: Path | None = None) -> WorkResult:
    """Apply ``mutations`` (none: the unmutated run), run the scope's tests, undo them; with
    numba ``"fresh"`` in a cache folder of its own that starts as a copy of ``core_cache``
    (empty when None)."""
    if scope.jit != "fresh":
        return mutate_and_test(mutations, test_command(scope), timeout)
    shared = os.environ["NUMBA_CACHE_DIR"]
    own = tempfile.mkdtemp(prefix="numba-", dir=STATE)
    if core_cache is not None:
        shutil.copytree(core_cache, own, dirs_exist_ok=True)
    os.environ["NUMBA_CACHE_DIR"] = own
    try:
        return mutate_and_test(mutations, test_command(scope), timeout)
    finally:
        os.environ["NUMBA_CACHE_DIR"] = shared
        shutil.rmtree(own, ignore_errors=True)


def _warm_core_cache(scope: Scope, tree: Path) -> tuple[WorkResult, Path]:
    """The unmutated run of a ``"fresh"`` scope, in an empty cache folder, and the part of that
    cache that no mutant of ``slosh_gym/envs`` can make stale (``BELOW_ENVS``), kept for the mutants."""
    if not scope.module.startswith("slosh_gym/envs/"):
        raise ValueError(f'numba "fresh" is for modules of slosh_gym/envs, not {scope.module}')
    warm = Path(tempfile.mkdtemp(prefix="numba-warm-", dir=STATE))
    shared = os.environ["NUMBA_CACHE_DIR"]
    os.environ["NUMBA_CACHE_DIR"] = str(warm)
    try:
        result = mutate_and_test((), test_command(scope), 3600)
    finally:
        os.environ["NUMBA_CACHE_DIR"] = shared
    core = STATE / "numba-core"
    shutil.rmtree(core, ignore_errors=True)
    core.mkdir()
    for package in BELOW_ENVS:
        folder = warm / numba_cache_folder(tree / package)
        if folder.is_dir():
            shutil.copytree(folder, core / folder.name)
    shutil.rmtree(warm, ignore_errors=True)
    return result, core


def _present_tests(name: str, scope: Scope) -> Scope:
    """The scope with only the test files the tree holds (an older ``--revision`` lacks the newer ones)."""
    present = tuple(t for t in scope.tests if Path(t.split("::")[0]).is_file())
    missing = sorted({t.split("::")[0] for t in scope.tests if t not in present})
    if not present:
        sys.exit(f"{name}: none of its test files is in this tree ({', '.join(missing)})")
    if missing:
        print(f"{name}: not in this tree, left out: {' '.join(missing)}", flush=True)
    return replace(scope, tests=present)


def run_scope(name: str, scope: Scope, max_mutants: int | None, retest: bool, fresh: bool, seed: int,
              revision: str | None) -> None:
    """Run the scope's pending mutants (a deterministic sample of ``max_mutants`` of them if given)
    against the checkout's tests, or ``revision``'s."""
    numba_cache = STATE / "numba-cache"
    refresh_tree(revision)
    tree = tree_for(revision)
    os.chdir(tree)
    scope = _present_tests(name, scope)
    _environment(scope, numba_cache, tree)
    db = _open_session(name, scope, fresh, tree)
    done = {item.job_id: result for item, result in db.completed_work_items}
    if retest:  # only the survivors, against today's tests
        todo = [item for item in db.work_items if item.job_id in done
                and done[item.job_id].test_outcome == TestOutcome.SURVIVED]
    else:
        todo = [item for item in db.work_items if item.job_id not in done]
    todo = sorted((i for i in todo if not EXCLUDED_OPERATORS.match(i.mutations[0].operator_name)), key=_position)
    if max_mutants is not None and len(todo) > max_mutants:
        todo = sorted(random.Random(seed).sample(todo, max_mutants), key=_position)
    print(f"{name}: {len(todo)} mutants to run; tests: {' '.join(scope.tests)} "
          f"(numba: {scope.jit})", flush=True)
    if not todo:
        return
    start = time.perf_counter()
    if scope.jit == "fresh":
        baseline, core_cache = _warm_core_cache(scope, tree)
    else:
        baseline, core_cache = _test(scope, (), timeout=3600), None
    elapsed = time.perf_counter() - start
    if baseline.test_outcome != TestOutcome.SURVIVED:
        sys.exit(f"{name}: the unmutated tests fail (numba: {scope.jit}):\n{baseline.output}")
    timeout = TIMEOUT_FACTOR * elapsed + 30.0
    print(f"  unmutated run {elapsed:.0f} s; timeout per mutant {timeout:.0f} s", flush=True)
    for n, item in enumerate(todo, 1):
        here = tuple(evolve(m, module_path=Path(scope.module)) for m in item.mutations)  # in this tree
        result = _test(scope, here, timeout, core_cache)
        db.set_result(item.job_id, result)
        m = item.mutations[0]
        print(f"  [{n}/{len(todo)}] {scope.module}:{m.start_pos[0]} {m.operator_name}: "
              f"{result.test_outcome or result.worker_outcome}", flush=True)


def report(names: Iterable[str]) -> None:
    """Print the score per module and every survivor (file:line, operator, the diff)."""
    equivalent = load_equivalent()
    rows = []
    for name in names:
        path = STATE / f"{name}.sqlite"
        if not path.exists():
            continue
        db = WorkDB(str(path), WorkDB.Mode.open)
        killed, survivors, listed, other = 0, [], 0, 0
        for item, result in sorted(db.completed_work_items, key=lambda pair: _position(pair[0])):
            if EXCLUDED_OPERATORS.match(item.mutations[0].operator_name):
                continue
            if result.test_outcome == TestOutcome.KILLED:
                killed += 1
            elif result.test_outcome == TestOutcome.SURVIVED:
                if is_equivalent(item, result, equivalent.get(name, ())):
                    listed += 1
                else:
                    survivors.append((item, result))
            else:
                other += 1  # no mutation possible or the run broke: neither killed nor survived
        tested = killed + len(survivors)
        score = 100.0 * killed / tested if tested else float("nan")
        total = sum(not EXCLUDED_OPERATORS.match(i.mutations[0].operator_name) for i in db.work_items)
        rows.append((name, total, tested + listed + other, killed, len(survivors), listed, other, score))
        for item, result in survivors:
            m = item.mutations[0]
            print(f"SURVIVED {SCOPES[name].module}:{m.start_pos[0]} {m.operator_name}")
            print("\n".join("    " + line for line in (result.diff or "").splitlines()
                             if not line.startswith(("---", "+++"))))
    print(f"\n{'module':<15} {'mutants':>7} {'run':>5} {'killed':>6} {'survived':>8} {'equiv.':>6} "
          f"{'other':>5} {'score':>7}")
    for name, total, run, killed, survived, listed, other, score in rows:
        print(f"{name:<15} {total:>7} {run:>5} {killed:>6} {survived:>8} {listed:>6} {other:>5} {score:>6.1f}%")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--module", action="append", choices=sorted(SCOPES), help="run this scope (repeatable)")
    parser.add_argument("--list", action="store_true", help="show the scopes and their tests")
    parser.add_argument("--report", action="store_true", help="only print the scores and survivors")
    parser.add_argument("--max-mutants", type=int, help="run at most this many pending mutants (a seeded sample)")
    parser.add_argument("--seed", type=int, default=0, help="the sample's seed")
    parser.add_argument("--retest", action="store_true", help="run only the survivors again (after adding tests)")
    parser.add_argument("--fresh", action="store_true", help="discard the scope's session and start over")
    parser.add_argument("--revision", help="mutate and test this git revision's files instead of the checkout's "
                                           "(e.g. the score before new tests)")
    args = parser.parse_args(argv)
    if args.list:
        for name, scope in SCOPES.items():
            print(f"{name:<15} {scope.module:<40} numba {scope.jit:<6} {' '.join(scope.tests)}")
        return
    names = args.module or list(SCOPES)
    if not args.report:
        for name in names:
            run_scope(name, SCOPES[name], args.max_mutants, args.retest, args.fresh, args.seed, args.revision)
    report(names)


if __name__ == "__main__":
    main()

"""Hand-made mutations that the suite once missed, or caught only with Basilisk installed: each is
applied to a copy of the working tree, the test files that must catch it run there (none of them
imports Basilisk), and the mutation is reported killed or survived. Not part of ``make test``
(each run compiles the kernels of its copy: 20 s to 2 min a mutation here).

    python benchmarks/known_mutations.py            # every mutation
    python benchmarks/known_mutations.py --list     # what each changes and which tests must catch it
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Mutation:
    name: str
    file: str
    original: str
    mutated: str
    tests: tuple[str, ...]


MUTATIONS = (
    Mutation("jet-damping sign", "slosh_gym/dynamics/thruster.py",
             "dvR = v.sub(dvR, v.scale(mdot, v.mv(k, omega)))", "dvR = v.add(dvR, v.scale(mdot, v.mv(k, omega)))",
             ("tests/dynamics/test_burn.py", "tests/validation/test_validation_without_basilisk.py")),
    Mutation("feed-line torque sign", "slosh_gym/dynamics/propellant.py",
             "return v.scale(-q / total, h_rate)", "return v.scale(q / total, h_rate)",
             ("tests/dynamics", "tests/validation/test_validation_without_basilisk.py")),
    Mutation("slosh damping drawn but never applied", "slosh_gym/envs/randomization.py",
             "p[self.i_damp] = self.damp0 * damping[:, None]", "p[self.i_damp] = self.damp0",
             ("tests/envs/test_envs_config.py",)),
    Mutation("precision floor 10x lower", "slosh_gym/envs/core.py",
             'tc["precision_floor"] = r.precision_floor_deg * DEG',
             'tc["precision_floor"] = r.precision_floor_deg * DEG / 10.0',
             ("tests/envs/test_envs_pointing.py", "tests/envs/test_envs_steering.py")),
    Mutation("allocator clipping a least-squares solution instead of scaling", "slosh_gym/allocation.py",
             "    return allocate_scaled(W, command, cost)[0]",
             "    return np.clip(np.linalg.lstsq(W, command, rcond=None)[0], 0.0, 1.0)",
             ("tests/dynamics/test_allocation.py", "tests/agents/test_agents_baselines.py")),
)


def copy_tree(dest: Path) -> None:
    """The tracked files of the working tree (as they are now) into dest."""
    files = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z"], capture_output=True, check=True).stdout
    for rel in filter(None, files.decode().split("\0")):
        src, target = ROOT / rel, dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():  # e.g. slosh_gym/configs -> ../configs: the same link in the copy
            os.symlink(os.readlink(src), target)
        elif src.is_file():
            shutil.copy2(src, target)


def pytest(tree: Path, tests: tuple[str, ...]) -> subprocess.CompletedProcess:
    """The tests in tree, stopping at the first failure (the copy's own numba cache, kept consistent by
    its cache guard)."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    env.pop("NUMBA_CACHE_DIR", None)
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-x", "-p", "no:randomly", "-p", "no:cacheprovider",
                           "-rf", *tests], cwd=tree, env=env, capture_output=True, text=True, timeout=1800)


def run(mutation: Mutation, tree: Path) -> tuple[bool, str]:
    """Apply the mutation in tree, run its tests, undo it; (killed, the failing test or pytest's last line).
    Killed means a test failed: an error while collecting the tests counts as not killed."""
    path = tree / mutation.file
    source = path.read_text()
    if source.count(mutation.original) != 1:
        sys.exit(f"{mutation.name}: {mutation.file} must hold {mutation.original!r} exactly once")
    path.write_text(source.replace(mutation.original, mutation.mutated))
    try:
        result = pytest(tree, mutation.tests)
    finally:
        path.write_text(source)
    failed = [line.split()[1] for line in result.stdout.splitlines() if line.startswith("FAILED ")]
    lines = result.stdout.strip().splitlines()
    return bool(failed), failed[0] if failed else (lines[-1] if lines else result.stderr.strip()[-200:])


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--list", action="store_true", help="list the mutations and their tests, run nothing")
    args = parser.parse_args(argv)
    if args.list:
        for m in MUTATIONS:
            print(f"{m.name}: {m.file}\n  - {m.original}\n  + {m.mutated}\n  tests: {' '.join(m.tests)}")
        return
    with tempfile.TemporaryDirectory(prefix="known-mutations-") as tmp:
        tree = Path(tmp)
        copy_tree(tree)
        tests = tuple(dict.fromkeys(t for m in MUTATIONS for t in m.tests))
        unmutated = pytest(tree, tests)
        if unmutated.returncode != 0:
            sys.exit(f"the unmutated tests fail:\n{unmutated.stdout[-3000:]}")
        survived = 0
        for m in MUTATIONS:
            killed, last = run(m, tree)
            survived += not killed
            print(f"{'KILLED  ' if killed else 'SURVIVED'} {m.name} ({last})", flush=True)
    print(f"{len(MUTATIONS) - survived} of {len(MUTATIONS)} killed")
    sys.exit(1 if survived else 0)


if __name__ == "__main__":
    main()

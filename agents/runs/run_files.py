"""A run folder's files, written so that no result is lost or half-written.

* ``write_text`` / ``write_csv``: a temporary file in the same folder, renamed over the target
  (``os.replace``): a reader sees the old or the new file, never part of one.
* ``write_set``: a folder of files that belong together (``model.zip`` + ``vecnormalize.pkl``
  [+ ``eval.json``]) is filled under a temporary name and then takes the place of the old folder
  in one step: on Linux by exchanging the two folders (``renameat2(RENAME_EXCHANGE)``), so the
  folder's name always holds a complete set; elsewhere by two renames (for an instant the old
  set is ``<name>.old``).
* ``write_pair``: a checkpoint's two files, statistics first, the model last: the model's name
  only ever appears once both are complete (an interrupt in between leaves at most a stray
  statistics file with no model, which no loader picks up).

Ctrl-C and SIGTERM are held while ``write_set`` and ``write_pair`` write (``interrupts_held``) and
raised as ``KeyboardInterrupt`` once the new set is in place: a ``KeyboardInterrupt`` raised inside
torch's zip writer aborts the whole process (SIGABRT). Any other failure during a write removes
the temporary files and leaves the previous state. ``RunFolder`` decides, before anything is
written, what a new run may do with its output folder (``check_output_folder``) and keeps the
run's records: ``evaluations.csv`` rows and ``run_info.json`` parts are appended on resume, the
best model is replaced only by a better one.
"""

from __future__ import annotations

import contextlib
import csv
import ctypes
import io
import json
import os
import shutil
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from slosh_gym.yaml_loader import loads

TMP_MARK = ".tmp-"
# the entries a training run writes into its output folder
RUN_ENTRIES = ("config.yaml", "run_info.json", "evaluations.csv", "best", "final", "checkpoints", "tb")


def _tmp_name(path: Path) -> Path:
    return path.with_name(f".{path.stem}{TMP_MARK}{os.getpid()}{path.suffix}")


def write_text(path: Path, text: str) -> None:
    """Replace ``path`` by ``text`` in one step."""
    tmp = _tmp_name(path)
    try:
        tmp.write_text(text)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """Replace ``path`` by a CSV of ``rows`` (columns: every key, in order of appearance)."""
    columns = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns)
    w.writeheader()
    w.writerows(rows)
    write_text(path, buf.getvalue())


def read_csv(path: Path) -> list[dict[str, Any]]:
    """The rows of a CSV written by ``write_csv`` (values as text), [] if there is none."""
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _exchange(a: Path, b: Path) -> bool:
    """Swap two folders atomically (Linux renameat2 RENAME_EXCHANGE); False if not supported."""
    if not sys.platform.startswith("linux"):
        return False
    libc = ctypes.CDLL(None, use_errno=True)
    renameat2 = getattr(libc, "renameat2", None)
    if renameat2 is None:
        return False
    at_fdcwd, rename_exchange = -100, 2
    return renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0


@contextlib.contextmanager
def interrupts_held() -> Iterator[None]:
    """SIGINT and SIGTERM that arrive inside the block are held and raised as ``KeyboardInterrupt``
    when it ends (unless that signal was ignored before); main thread only, elsewhere a no-op."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: list[int] = []
    previous = {sig: signal.signal(sig, lambda signum, frame: held.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    if any(previous[signal.Signals(sig)] is not signal.SIG_IGN for sig in held):
        raise KeyboardInterrupt


def write_set(folder: Path, write: Callable[[Path], None]) -> None:
    """Fill a fresh folder with ``write(tmp_folder)`` and put it in ``folder``'s place, all or nothing."""
    with interrupts_held():
        _write_set(folder, write)


def _write_set(folder: Path, write: Callable[[Path], None]) -> None:
    tmp = folder.with_name(f".{folder.name}{TMP_MARK}{os.getpid()}")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    try:
        write(tmp)
        if not folder.exists():
            os.rename(tmp, folder)
        elif not _exchange(tmp, folder):
            old = folder.with_name(f"{folder.name}.old")
            shutil.rmtree(old, ignore_errors=True)
            os.rename(folder, old)
            os.rename(tmp, folder)
            shutil.rmtree(old)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)  # the partial new set, or the old one after an exchange


def write_pair(model_path: Path, stats_path: Path | None, save_model: Callable[[Path], None],
               save_stats: Callable[[Path], None]) -> None:
    """A model file and its statistics file, each through a temporary name; the model last."""
    with interrupts_held():
        _write_pair(model_path, stats_path, save_model, save_stats)


def _write_pair(model_path: Path, stats_path: Path | None, save_model: Callable[[Path], None],
                save_stats: Callable[[Path], None]) -> None:
    tmp_model = _tmp_name(model_path)
    tmp_stats = _tmp_name(stats_path) if stats_path is not None else None
    try:
        save_model(tmp_model)
        if tmp_stats is not None and stats_path is not None:  # both or neither
            save_stats(tmp_stats)
            os.replace(tmp_stats, stats_path)
        os.replace(tmp_model, model_path)
    finally:
        tmp_model.unlink(missing_ok=True)
        if tmp_stats is not None:
            tmp_stats.unlink(missing_ok=True)


def remove_stale_temporaries(folder: Path) -> None:
    """Temporary files and folders an earlier process left when it was killed (SIGKILL, power loss)."""
    for path in [folder, *(p for p in folder.iterdir() if p.is_dir())] if folder.is_dir() else []:
        for stale in path.glob(f".*{TMP_MARK}*"):
            if stale.is_dir():
                shutil.rmtree(stale, ignore_errors=True)
            else:
                stale.unlink(missing_ok=True)


def check_output_folder(out: Path, resume: bool, overwrite: bool) -> None:
    """Refuse a non-empty output folder unless ``resume`` (append to its records) or
    ``overwrite`` (replace its run) says what to do; ``ValueError`` naming the folder."""
    if resume and overwrite:
        raise ValueError("--resume and --overwrite: choose one (resume appends to the output folder's records, "
                         "overwrite replaces them)")
    if out.exists() and not out.is_dir():
        raise ValueError(f"output_dir: {str(out)!r} is a file, not a folder")
    content = sorted(p.name for p in out.iterdir()) if out.is_dir() else []
    if content and not (resume or overwrite):
        raise ValueError(f"output_dir: {str(out)!r} is not empty ({', '.join(content[:6])}"
                         f"{', ...' if len(content) > 6 else ''}); pass --resume CHECKPOINT to continue that run "
                         f"(its records are appended to) or --overwrite to replace it, or choose another --output")


# what 'slosh-gym evaluate' writes into its output folder (and --overwrite replaces)
EVALUATION_FILES = ("summary.json", "summary.csv", "summary.md", "comparison.png", "*_episodes.csv",
                    "episode_*_seed*.png", "rigid_reference_*.md", "rigid_reference_*.json", "rigid_reference_*.png")


def check_evaluation_folder(out: Path, overwrite: bool) -> list[Path]:
    """Before an evaluation runs: ``out`` must be (or become) a folder, and an empty one unless
    ``overwrite``; ``ValueError`` naming the path otherwise, so no episode runs for files that
    could not be written. Returns the earlier evaluation files ``overwrite`` replaces (the caller
    removes them once everything else is checked; nothing else in the folder is touched)."""
    for parent in (out, *out.parents):
        if parent.exists() and not parent.is_dir():
            raise ValueError(f"--output: {str(parent)!r} is a file, not a folder"
                             + (f" (in {str(out)!r})" if parent != out else ""))
    if not out.is_dir():
        return []
    written = [p for pattern in EVALUATION_FILES for p in out.glob(pattern)]
    blocked = [p.name for p in written if p.is_dir()]
    if blocked:
        raise ValueError(f"--output: {str(out)!r} holds folder(s) {blocked} where evaluate writes files")
    content = sorted(p.name for p in out.iterdir())
    if content and not overwrite:
        raise ValueError(f"--output: {str(out)!r} is not empty ({', '.join(content[:6])}"
                         f"{', ...' if len(content) > 6 else ''}); pass --overwrite to replace its evaluation "
                         "files, or choose another --output (two evaluations' files would mix)")
    return written


def clear_run(out: Path) -> None:
    """Remove a run's own entries (``RUN_ENTRIES``) from its folder (``--overwrite``)."""
    for name in RUN_ENTRIES:
        path = out / name
        if path.is_dir():
            shutil.rmtree(path)
        else:
            path.unlink(missing_ok=True)


def read_json(path: Path, keys: tuple[str, ...] = ()) -> dict[str, Any]:
    """The JSON object in one of a run's records; ``ValueError`` naming the file if it is cut off,
    not an object or lacks one of ``keys``."""
    try:
        data = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: not a readable JSON record of the run ({exc}); a cut-off or edited file: "
                         "restore it, or start the run anew with --overwrite") from None
    missing = [k for k in keys if not isinstance(data, dict) or k not in data]
    if not isinstance(data, dict) or missing:
        raise ValueError(f"{path}: not a record of the run (expected a JSON object with {list(keys)}; "
                         f"missing {missing or 'an object'}); restore it, or start the run anew with --overwrite")
    return data


class RunFolder:
    """The records of the run in ``out``: run_info parts, evaluations, the best model's score."""

    def __init__(self, out: Path) -> None:
        self.out = out
        self.evaluations = read_csv(out / "evaluations.csv")
        self.earlier_parts = self._earlier_parts()
        best = out / "best" / "eval.json"
        self.best_key: tuple[float, float] = (-1.0, -float("inf"))
        if best.exists():
            row = read_json(best, ("success_rate", "mean_return"))
            self.best_key = (float(row["success_rate"]), float(row["mean_return"]))

    def _earlier_parts(self) -> list[dict[str, Any]]:
        path = self.out / "run_info.json"
        if not path.exists():
            return []
        info = read_json(path)
        config = self.out / "config.yaml"
        if config.exists():
            info.setdefault("config", loads(config.read_text(), str(config)))
        return [*info.pop("earlier_parts", []), info]

    def write_info(self, info: dict[str, Any]) -> None:
        """run_info.json: this part's record, the earlier parts' under ``earlier_parts``."""
        record = {**info, "earlier_parts": self.earlier_parts} if self.earlier_parts else info
        write_text(self.out / "run_info.json", json.dumps(record, indent=2))

    def add_evaluation(self, row: dict[str, Any]) -> None:
        self.evaluations.append(row)
        write_csv(self.out / "evaluations.csv", self.evaluations)

    def is_best(self, key: tuple[float, float]) -> bool:
        """Whether an evaluation with (success rate, mean return) ``key`` beats every earlier one."""
        return key > self.best_key


"""Paired comparisons of two controllers (or two vehicles) on the same episodes.

Every paired figure in the project (slosh/rigid, baseline/PPO, shaped/unshaped) is the ratio of
the two runs' means of one per-episode metric, ``mean(a) / mean(b)``, with a paired percentile
bootstrap 95 % confidence interval: episodes are resampled with replacement, each resample keeps
the pairs (a_i, b_i) together, and the interval is the 2.5 and 97.5 percentiles of the
resampled ratios. The ratio of means (not the mean of per-episode ratios) keeps episodes whose
metric is 0 in one run (e.g. already settled at the start) and weights each episode by its
size. The resampling generator is seeded, so a table is reproducible.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

CONFIDENCE = 0.95
RESAMPLES = 10_000


@dataclass(frozen=True)
class PairedRatio:
    """mean(a) / mean(b) over n paired episodes and its bootstrap confidence interval."""

    ratio: float
    low: float
    high: float
    n: int

    def __str__(self) -> str:
        return f"x{self.ratio:.2f} [{self.low:.2f}, {self.high:.2f}]"

    def excludes(self, value: float) -> bool:
        """Whether the interval lies entirely on one side of ``value``."""
        return self.low > value or self.high < value


def paired_ratio(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray, confidence: float = CONFIDENCE,
                 resamples: int = RESAMPLES, seed: int = 0) -> PairedRatio:
    """Ratio of means mean(a) / mean(b) of paired per-episode values, with its paired
    percentile bootstrap interval at ``confidence``."""
    x, y = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if x.ndim != 1 or x.shape != y.shape:
        raise ValueError(f"paired_ratio: a and b must be 1-D of the same length (got {x.shape} and {y.shape})")
    if x.size < 2:
        raise ValueError(f"paired_ratio: needs at least 2 pairs (got {x.size})")
    if not (np.isfinite(x).all() and np.isfinite(y).all()):
        raise ValueError("paired_ratio: every value must be finite")
    if (x < 0).any() or (y < 0).any() or y.sum() <= 0.0:
        raise ValueError("paired_ratio: values must be >= 0 with a positive sum of b")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"paired_ratio: confidence must be in (0, 1) (got {confidence})")
    idx = np.random.default_rng(seed).integers(0, x.size, (resamples, x.size))
    den = y[idx].sum(axis=1)
    ratios = x[idx].sum(axis=1)[den > 0] / den[den > 0]
    tail = 50.0 * (1.0 - confidence)
    low, high = np.percentile(ratios, [tail, 100.0 - tail])
    return PairedRatio(float(x.sum() / y.sum()), float(low), float(high), int(x.size))

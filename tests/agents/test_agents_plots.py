"""The comparison figure (agents.evaluation.plots): the task's headline metrics, paired per seed, common bins."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from agents.cli import main
from agents.evaluation.comparison import Horizons, headline_metrics
from agents.evaluation.plots import common_bins, comparison_figure, informative
from tests.helpers import assert_drawn

SEEDS = list(range(100, 120))


def _rows(scale: float, success: bool = True, **fixed: float) -> list[dict[str, Any]]:
    """Per-episode rows of one policy: every error metric ``scale`` x a per-seed draw."""
    draw = np.random.default_rng(0).lognormal(0.0, 1.5, len(SEEDS))
    return [{"seed": s, "length": 300, "success": success, "settling_time_s": 20.0 * d, "rms_error_deg": scale * d,
             "final_error_deg": 0.01 * scale * d, "delta_v_direction_error_deg": 0.5 * scale * d,
             "delta_v_loss": 1e-5 * scale * d,
             "propellant_used_kg": 7.0 + scale, **fixed} for s, d in zip(SEEDS, draw, strict=True)]


def _axes_by_xlabel(fig: Any) -> dict[str, Any]:
    return {ax.get_xlabel(): ax for ax in fig.axes}


def test_common_bins_are_shared_and_log_spaced_when_the_values_span_decades() -> None:
    edges, log = common_bins([np.array([0.001, 0.01]), np.array([0.5, np.nan, 2.0])], bins=10)
    assert log and len(edges) == 11
    assert edges[0] == pytest.approx(0.001) and edges[-1] == pytest.approx(2.0)
    np.testing.assert_allclose(np.diff(np.log10(edges)), np.log10(2000.0) / 10)


def test_common_bins_are_linear_within_a_decade_or_with_zeros_and_refuse_no_values() -> None:
    edges, log = common_bins([np.array([2.0, 3.0]), np.array([5.0])], bins=3)
    assert not log
    np.testing.assert_allclose(edges, [2.0, 3.0, 4.0, 5.0])
    assert not common_bins([np.array([0.0, 100.0])])[1]
    with pytest.raises(ValueError, match="no finite value"):
        common_bins([np.array([np.nan])])


def test_a_metric_equal_in_every_episode_carries_no_information() -> None:
    assert not informative([np.zeros(5), np.zeros(3)])
    assert informative([np.zeros(5), np.array([0.0, 0.1])])


def test_burn_figure_leads_with_the_delta_v_lost_paired_per_seed() -> None:
    results = {"ppo": (_rows(0.5), []), "shaped": (_rows(1.0), []), "pd": (_rows(8.0), [])}
    fig = comparison_figure(results, headline_metrics("SloshGym/Burn-v0"), Horizons(0.2), reference="shaped")
    paired = fig.axes[0]
    assert paired.get_xlabel() == "shaped: ΔV lost [fraction]"
    assert paired.get_xscale() == "log"
    assert "paired" in paired.get_title()
    legend = [t.get_text() for t in paired.get_legend().get_texts()]
    assert legend[0] == "ppo: x0.50 [0.50, 0.50], lower on 20/20"
    assert any(ax.get_xlabel() == "ΔV-direction error [deg]" for ax in fig.axes[1:])
    assert any(ax.get_xlabel() == "ΔV lost [fraction]" for ax in fig.axes[1:])


def test_histograms_share_their_bin_edges_across_policies() -> None:
    results = {"a": (_rows(0.01), []), "b": (_rows(1.0), [])}
    fig = comparison_figure(results, ("rms_error_deg",), Horizons(0.2))
    hist = _axes_by_xlabel(fig)["RMS attitude error [deg]"]
    outlines = [patch.get_xy()[:, 0] for patch in hist.patches]
    assert len(outlines) == 2
    edges, log = common_bins([np.array([r["rms_error_deg"] for r in rows]) for rows, _ in results.values()])
    assert log
    for x in outlines:
        np.testing.assert_allclose(np.unique(x), edges)


def test_panels_without_information_are_dropped() -> None:
    pointing = headline_metrics("SloshGym/Pointing-v0")
    same = {"ppo": (_rows(0.5, propellant_used_kg=0.0), []), "pd": (_rows(1.0, propellant_used_kg=0.0), [])}
    labels = [ax.get_xlabel() for ax in comparison_figure(same, pointing, Horizons(0.2)).axes]
    assert not any("propellant" in label for label in labels)
    assert "" not in labels  # the success bars (no x label) are drawn only when the rates differ
    assert labels == ["ppo: settling time [s]", "settling time [s]", "RMS attitude error [deg]",
                      "final attitude error [deg]"]
    differ = {"ppo": (_rows(0.5), []), "pd": (_rows(1.0, success=False), [])}
    fig = comparison_figure(differ, pointing, Horizons(0.2))
    assert "propellant used [kg]" in [ax.get_xlabel() for ax in fig.axes]
    assert any(ax.get_ylabel() == "success rate [%]" for ax in fig.axes)


def test_comparison_figure_rejects_unpaired_runs_an_unknown_reference_and_nothing_to_draw() -> None:
    rows = _rows(1.0)
    with pytest.raises(ValueError, match="same seeds"):
        comparison_figure({"a": (rows, []), "b": (rows[::-1], [])}, ("rms_error_deg",), Horizons(0.2))
    with pytest.raises(ValueError, match="reference: 'c'"):
        comparison_figure({"a": (rows, []), "b": (rows, [])}, ("rms_error_deg",), Horizons(0.2), reference="c")
    with pytest.raises(ValueError, match="nothing to draw"):
        comparison_figure({"a": (_rows(1.0, propellant_used_kg=0.0), [])}, ("propellant_used_kg",), Horizons(0.2))


def test_rigid_reference_writes_the_paired_slosh_vs_rigid_figure(tmp_path, capsys) -> None:
    main(["evaluate", "baseline:mrp_pd", "--episodes", "3", "--plot-episodes", "0", "--output", str(tmp_path),
          "--env-kwargs", '{"max_episode_steps": 20}', "--rigid-reference"])
    png = tmp_path / "rigid_reference_mrp_pd.png"
    assert_drawn(png)
    assert_drawn(tmp_path / "comparison.png")

"""The generality benchmark's scoring (ladar_core.evaluation.generality)."""

from __future__ import annotations

import numpy as np
import pytest

from ladar_core.evaluation.generality import constrained_runs, family_run, summarize


@pytest.fixture(scope="module")
def run():
    return family_run(2, ("histogram", "icp"), keep_poses=True)  # 5 Hz, 19 s: a quick member


def test_a_family_run_scores_each_matcher_by_its_largest_error_per_minute(run):
    assert set(run["matchers"]) == {"histogram", "icp"}
    assert 0.0 <= run["observable_share"] <= 1.0
    for scored in run["matchers"].values():
        poses, truth = scored["poses"], scored["truth"]
        assert poses.shape == truth.shape == (run["scans"], 3)
        assert np.allclose(poses[0], truth[0])  # the estimate starts at the true first pose
        minutes = run["parameters"]["duration_s"] / 60.0
        largest = 100 * np.hypot(*(poses - truth)[:, :2].T).max()
        assert scored["drift_cm_per_min"] == pytest.approx(largest / minutes, rel=0.05)
        assert 0 <= scored["axes_beyond_3sigma"] <= scored["axes_checked"]


def _fake(seed, histogram, icp, observable=1.0, checked=100, beyond=1):
    row = {
        "heading_deg_per_min": 1.0,
        "worst_10s_cm_per_min": 1.0,
        "unusable": 0,
        "axes_checked": checked,
        "axes_beyond_3sigma": beyond,
        "ms_per_scan": 1.0,
    }
    return {
        "parameters": {"seed": seed},
        "scans": 10,
        "observable_share": observable,
        "matchers": {
            "histogram": {**row, "drift_cm_per_min": histogram},
            "icp": {**row, "drift_cm_per_min": icp},
        },
    }


def test_summaries_count_runs_above_ten_and_above_three_times_icp():
    runs = [_fake(0, 1.0, 1.0), _fake(1, 20.0, 5.0, observable=0.5), _fake(2, 12.0, 6.0, beyond=3)]
    s = summarize(runs, "histogram", worst=2)
    assert s["drift_cm_per_min"]["median"] == 12.0 and s["drift_cm_per_min"]["worst"] == 20.0
    assert s["runs_above_10_cm_per_min"] == 2
    assert s["runs_worse_than_3x_icp"] == 1  # 20 > 3 x 5; 12 < 3 x 6
    assert s["share_beyond_3sigma"] == pytest.approx(5 / 300)
    assert [w["seed"] for w in s["worst_runs"]] == [1, 2]
    assert [r["parameters"]["seed"] for r in constrained_runs(runs)] == [0, 2]
    assert summarize([], "histogram") == {"runs": 0}

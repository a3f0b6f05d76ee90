"""Scan time stamps: dropped frames, rates, reversals."""

from __future__ import annotations

import numpy as np
import pytest

from ladar_core.evaluation.timestamps import analyse_timestamps


def test_dropped_frames_and_effective_rate():
    times = np.delete(np.arange(0.0, 10.0, 0.1), [5, 20, 21, 50])  # 1 + 2 + 1 scans missing
    report = analyse_timestamps(times)
    assert report.nominal_rate == pytest.approx(10.0)
    assert report.dropped == 4 and report.gaps == 3
    assert report.effective_rate == pytest.approx((times.size - 1) / 9.9)
    assert report.reversals == 0


def test_jitter_is_not_a_drop():
    rng = np.random.default_rng(2)
    times = np.arange(0.0, 5.0, 0.1) + rng.uniform(-0.02, 0.02, 50)
    report = analyse_timestamps(times)
    assert report.dropped == 0 and report.gaps == 0
    assert report.nominal_rate == pytest.approx(10.0, rel=0.05)


def test_a_stamp_stepping_back_is_counted():
    times = np.array([0.0, 0.1, 0.2, 0.15, 0.4, 0.5])
    assert analyse_timestamps(times).reversals == 1


def test_intel_log_rate(intel_log):
    summary = analyse_timestamps(intel_log.times).summary()
    assert summary["scans"] == 13631
    assert summary["reversals"] == 631
    assert 4.0 < summary["effective_rate_hz"] < 6.0


@pytest.mark.parametrize("times", [[1.0], [1.0, np.nan], [2.0, 2.0, 2.0]])
def test_bad_stamps(times):
    with pytest.raises(ValueError, match="Expected"):
        analyse_timestamps(times)

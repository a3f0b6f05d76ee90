"""The thesis's moving-average filter and the one check of its setting that every user shares."""

from __future__ import annotations

import numpy as np
import pytest

from ladar_core.evaluation.experiments import Trial
from ladar_core.matchers import HistogramConfig, ThesisConfig
from ladar_core.prep.filters import MAX_FILTER_SETTING, check_filter_setting, moving_average

POINTS = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 3.0], [3.0, 0.0], [4.0, 6.0]])


def test_moving_average_by_hand_open_and_closed():
    # Setting 3: each point with one neighbour a side; an open scan shrinks the window at its ends.
    open_scan = moving_average(POINTS, 3, closed=False)
    np.testing.assert_allclose(open_scan[0], [0.5, 0.0])
    np.testing.assert_allclose(open_scan[2], [2.0, 1.0])
    np.testing.assert_allclose(open_scan[4], [3.5, 3.0])
    # Closed: the first point's window wraps round to the last.
    closed_scan = moving_average(POINTS, 3, closed=True)
    np.testing.assert_allclose(closed_scan[0], [5.0 / 3.0, 2.0])
    # An even setting takes one more point after the centre than before it.
    np.testing.assert_allclose(moving_average(POINTS, 2, closed=False)[1], [1.5, 1.5])


@pytest.mark.parametrize("setting", [0, 1])
def test_settings_0_and_1_leave_the_scan_as_it_is(setting):
    out = moving_average(POINTS, setting, closed=True)
    np.testing.assert_array_equal(out, POINTS)
    assert out is not POINTS


@pytest.mark.parametrize("setting", [-1, 2.5, 15.0, True, MAX_FILTER_SETTING + 1, "15", None])
def test_bad_settings_are_refused_everywhere_with_one_message(setting):
    for make in (
        check_filter_setting,
        lambda s: moving_average(POINTS, s, closed=False),
        lambda s: ThesisConfig(filter_setting=s),
        lambda s: HistogramConfig(filter_setting=s),
        lambda s: Trial(filter_setting=s),
    ):
        with pytest.raises(ValueError, match=r"setting to be an integer in \[0, 1000\], got"):
            make(setting)


def test_whole_numbers_of_any_integer_type_are_accepted():
    assert check_filter_setting(np.int64(15)) == 15
    assert type(check_filter_setting(np.int64(15))) is int
    assert HistogramConfig(filter_setting=np.int64(10)).filter_setting == 10
    assert Trial(filter_setting=np.int32(10)).filter_setting == 10

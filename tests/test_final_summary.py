"""One setting's rows, final errors in cm and degrees, and their table
(ladar_core.evaluation.trial_statistics), a sweep's outcome by setting, pair-match error
summaries and relation stamps (metrics), and the mean ± σ text (results.format_mean_sd)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ladar_core.evaluation.metrics import pair_error_summary, relation_indices
from ladar_core.evaluation.results import format_mean_sd
from ladar_core.evaluation.trial_statistics import (
    SweepOutcome,
    final_errors,
    final_summary,
    select_rows,
    summary_table,
)

FINAL_X = {"a": [0.10, 0.30, -0.10], "b": [1.0, 1.0, 1.0]}  # metres, per replicate


def _frame() -> pd.DataFrame:
    """Two settings of three 2-minute trials; errors grow linearly to their final values."""
    rows = []
    for label, finals in FINAL_X.items():
        for replicate, ex in enumerate(finals):
            for time in (0.0, 60.0, 120.0):
                share = time / 120.0
                rows.append(
                    {
                        "label": label,
                        "noise": 0.02,
                        "replicate": replicate,
                        "seed": replicate,
                        "time": time,
                        "ex": share * ex,
                        "ey": share * 0.2,
                        "epos": share * math.hypot(ex, 0.2),
                        "eheading": share * math.radians(1.0),
                        "usable": not (replicate == 0 and time == 60.0),
                    }
                )
    return pd.DataFrame(rows)


def test_final_summary_of_one_setting_in_cm_and_degrees():
    per_trial, over = final_errors(_frame(), by="label")
    s = final_summary(over, per_trial, label="a")
    assert s["trials"] == 3 and s["minutes"] == pytest.approx(2.0) and s["duration_s"] == 120
    assert s["x_mean_cm"] == pytest.approx(10.0)
    assert s["x_std_cm"] == pytest.approx(100 * np.std([0.1, 0.3, -0.1], ddof=1))
    assert s["x_abs_mean_cm"] == pytest.approx(100 * 0.5 / 3)
    assert s["y_mean_cm"] == pytest.approx(20.0) and s["y_std_cm"] == pytest.approx(0.0)
    positions = [100 * math.hypot(x, 0.2) for x in FINAL_X["a"]]
    assert s["position_median_cm"] == pytest.approx(np.median(positions))
    assert s["position_worst_cm"] == pytest.approx(max(positions))
    assert s["position_of_means_cm"] == pytest.approx(math.hypot(10.0, 20.0))
    assert s["heading_mean_deg"] == pytest.approx(1.0) and s["heading_deg_per_min"] == 0.5
    assert s["growth_cm_per_min"] == pytest.approx(np.mean(positions) / 2)
    assert s["x_std_cm_per_min"] == pytest.approx(s["x_std_cm"] / 2)
    assert s["unusable_per_trial"] == pytest.approx(1 / 3)
    assert final_summary(over, per_trial, label="b")["x_std_cm"] == pytest.approx(0.0)


def test_a_missing_or_ambiguous_setting_is_a_key_error():
    per_trial, over = final_errors(_frame(), by="label")
    with pytest.raises(KeyError, match="label='c'"):
        final_summary(over, per_trial, label="c")
    with pytest.raises(KeyError, match="2 settings"):
        final_summary(over, per_trial)
    with pytest.raises(KeyError, match="no column 'rate'"):
        select_rows(over, rate=10.0)


def test_select_rows_matches_floats_by_closeness_and_others_exactly():
    frame = pd.DataFrame({"label": ["a", "a", "b"], "noise": [0.1 + 0.2, 0.5, 0.3]})
    assert select_rows(frame, noise=0.3).index.tolist() == [0, 2]
    assert select_rows(frame, label="a", noise=0.3).index.tolist() == [0]


def test_summary_table_labels_columns_with_units_and_counts_without_decimals():
    per_trial, over = final_errors(_frame(), by="label")
    rows = {k: final_summary(over, per_trial, label=k) for k in FINAL_X}
    html = summary_table(rows, ["trials", "x_mean_cm"], "Final errors").to_html()
    assert "x mean (cm)" in html and "Final errors" in html
    assert ">3<" in html and ">10.0<" in html and ">100.0<" in html
    with pytest.raises(ValueError, match="no summaries"):
        summary_table({})


@pytest.mark.parametrize(
    ("args", "kwargs", "text"),
    [
        ((1.234, 0.3456), {}, "1.2 ± 0.3"),
        ((1.234, 0.3456), {"digits": 2, "unit": "cm"}, "1.23 ± 0.35 cm"),
        ((1.234, None), {"unit": "cm"}, "1.2 cm"),
        ((1.234, math.nan), {}, "1.2"),
        ((math.inf, 0.1), {}, "n/a"),
    ],
)
def test_format_mean_sd(args, kwargs, text):
    assert format_mean_sd(*args, **kwargs) == text


def _swept() -> pd.DataFrame:
    """:func:`_frame` as a sweep's frame of one trajectory started at the origin, facing east
    (so that the navigation frame is the frame itself), with the counts a sweep records."""
    frame = _frame()
    frame["trajectory"] = "t"
    for c in ("x", "y"):
        frame[f"{c}_true"] = 0.0
        frame[f"{c}_est"] = frame[f"e{c}"]
    frame["heading_true"] = 0.0
    frame["heading_est"] = frame["eheading"]
    frame.attrs.update(trials=6, computed=4, cached=2)
    return frame


def test_a_sweep_outcome_gives_each_setting_its_bands_summary_and_wrong_turns():
    outcome = SweepOutcome(_swept(), {"t": (0.0, 0.0, 0.0)}, by="label", threshold_deg=45.0)
    per_trial, over = final_errors(_frame(), by="label")
    expected = final_summary(over, per_trial, label="a")
    summary = outcome.summary(label="a")
    assert summary.pop("wrong_turns") == 0
    assert summary == pytest.approx(expected)
    band = outcome.band(label="b")
    assert band["time"].tolist() == [0.0, 60.0, 120.0]
    assert band["ex_mean"].tolist() == pytest.approx([0.0, 0.5, 1.0])
    assert outcome.sweep_record(1.5) == {"trials": 6, "computed": 4, "cached": 2, "seconds": 1.5}


def test_pair_error_summary_counts_only_usable_matches():
    truths = np.zeros((4, 3))
    estimates = np.array(
        [[0.03, 0.04, 0.0], [0.0, 0.0, math.radians(2.0)], [9.0, 9.0, 3.0], [0.0, 0.1, 0.0]]
    )
    s = pair_error_summary(estimates, truths, [True, True, False, True])
    assert s["unusable"] == 1
    assert s["translation_max_cm"] == pytest.approx(10.0)
    assert s["translation_median_cm"] == pytest.approx(5.0)
    assert s["rotation_median_deg"] == pytest.approx(0.0)
    assert s["rotation_p95_deg"] == pytest.approx(np.percentile([0, 2, 0], 95))
    none = pair_error_summary(estimates, truths, [False] * 4)
    assert none["unusable"] == 4 and math.isnan(none["translation_median_cm"])
    with pytest.raises(ValueError, match="as many"):
        pair_error_summary(estimates, truths, [True])


def test_relation_indices_find_stamps_to_the_microsecond():
    class Relations:
        t1 = np.array([1.0000004, 2.0, 7.0])
        t2 = np.array([2.0, 3.0000001, 1.0])

    i1, i2 = relation_indices([1.0, 2.0, 3.0, 3.0], Relations())
    assert i1.tolist() == [0, 1, -1] and i2.tolist() == [1, 2, 0]

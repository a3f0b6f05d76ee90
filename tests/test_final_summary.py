"""One setting's rows, final errors in cm and degrees, and their table
(ladar_core.evaluation.trial_statistics), and the mean ± σ text (results.format_mean_sd)."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ladar_core.evaluation.results import format_mean_sd
from ladar_core.evaluation.trial_statistics import (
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

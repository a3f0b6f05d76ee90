"""Figure helpers: what they draw, and clear errors on frames they cannot draw."""

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from ladar_core.plotting import plot_error_bands


def bands():
    time = np.array([0.0, 1.0, 2.0])
    return pd.DataFrame(
        {
            "time": time,
            "ex_mean": [0.0, 0.01, 0.02],
            "ex_std": [0.0, 0.01, np.nan],  # a single trial's sigma is NaN: drawn as zero
            "ey_mean": [0.0, -0.02, -0.04],
            "ey_std": [0.0, 0.02, 0.04],
            "eheading_mean": np.radians([0.0, 1.0, 2.0]),
            "eheading_std": np.radians([0.0, 0.5, 1.0]),
        }
    )


def test_error_bands_in_cm_and_degrees():
    axes = plot_error_bands(bands(), label="2D", color="tab:red")
    assert axes.shape == (3,)
    x_line, y_line, h_line = (ax.get_lines()[0] for ax in axes)
    np.testing.assert_allclose(x_line.get_ydata(), [0.0, 1.0, 2.0])
    np.testing.assert_allclose(y_line.get_ydata(), [0.0, -2.0, -4.0])
    np.testing.assert_allclose(h_line.get_ydata(), [0.0, 1.0, 2.0])
    band = axes[1].collections[0].get_paths()[0].vertices[:, 1]
    assert band.min() == pytest.approx(-8.0) and band.max() == pytest.approx(0.0)
    x_band = axes[0].collections[0].get_paths()[0].vertices[:, 1]
    assert x_band.max() == pytest.approx(2.0)  # mean + 0 at the NaN sigma
    assert axes[2].get_ylabel() == "heading error (deg)" and axes[2].get_xlabel() == "time (s)"
    assert x_line.get_label() == "2D mean"
    plt.close("all")


def test_error_bands_on_given_axes_and_bad_input():
    _, given = plt.subplots(1, 2)
    out = plot_error_bands(bands(), given, errors=("ey", "eheading"))
    assert out[0] is given[0] and out[0].get_ylabel() == "y error (cm)"
    with pytest.raises(ValueError, match="one per error"):
        plot_error_bands(bands(), given)
    with pytest.raises(ValueError, match="errors among"):
        plot_error_bands(bands(), errors=("ez",))
    with pytest.raises(ValueError, match="lacks the columns"):
        plot_error_bands(bands().drop(columns="ey_std"))
    with pytest.raises(ValueError, match="several settings"):
        plot_error_bands(pd.concat([bands(), bands()]))
    plt.close("all")

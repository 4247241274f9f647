"""Log-axis tick labels without mathtext (rubsim.plots.figures.power_of_ten_label)."""

import io

import numpy as np

from rubsim.plots.figures import new_figure, plain_log_labels, power_of_ten_label


def test_decades_get_superscript_powers_and_other_values_their_digits():
    assert power_of_ten_label(1e-3) == "10⁻³"
    assert power_of_ten_label(1.0) == "10⁰"
    assert power_of_ten_label(1e12) == "10¹²"
    assert power_of_ten_label(2e-3) == "0.002"
    assert power_of_ten_label(0.0) == "" and power_of_ten_label(float("nan")) == ""


def test_log_axis_of_a_figure_shows_the_decades_it_spans():
    """The drawn tick labels of a log axis from 1e-5 to 1 are 10⁻⁵ ... 10⁰ (and no '$')."""
    fig, ax = new_figure()
    ax.semilogy(np.arange(6), 10.0 ** -np.arange(6)[::-1])
    ax.minorticks_off()
    plain_log_labels(fig)
    fig.savefig(io.BytesIO(), format="png", dpi=20)
    shown = [t.get_text() for t in ax.get_yticklabels() if t.get_visible()]
    assert {"10⁻⁵", "10⁻³", "10⁰"} <= set(shown)
    assert not any("$" in s for s in shown)
    assert ax.xaxis.get_major_formatter().__class__.__name__ != "FuncFormatter"  # linear axis

"""The linear-analysis figures render headless (Agg) and carry labelled, unit-bearing axes."""

from __future__ import annotations

import io

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure
from test_modal_friswell import book_rig

from rubsim.analysis.campbell import campbell
from rubsim.analysis.modal import modal
from rubsim.analysis.unbalance import unbalance_response
from rubsim.plots.linear import plot_bode, plot_campbell, plot_mode_shape, plot_polar
from rubsim.units import RPM

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def rig():
    return book_rig()


def _render(fig: Figure) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    assert buf.getvalue()[:4] == b"\x89PNG"


def test_plot_campbell(rig):
    """Campbell diagram (frequency in Hz against rpm) with the 1X line."""
    res = campbell(rig, np.linspace(0, 6000, 13) * RPM, n_modes=8)
    fig = plot_campbell(res, orders=(1, 2))
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert ax.get_xlabel() == "Spin speed (rpm)" and "(Hz)" in ax.get_ylabel()
    _render(fig)


def test_plot_bode_and_polar(rig):
    """Bode (µm pk-pk and phase lag in deg against rpm) and polar plots of one node."""
    res = unbalance_response(rig, np.linspace(100, 6000, 60) * RPM)
    fig = plot_bode(res, "disk2")
    amp_ax, ph_ax = fig.axes[:2]
    assert "µm pk-pk" in amp_ax.get_ylabel() and "deg" in ph_ax.get_ylabel()
    assert ph_ax.get_xlabel() == "Spin speed (rpm)"
    _render(fig)
    fig = plot_polar(res, "disk2")
    assert isinstance(fig, Figure)
    _render(fig)


@pytest.mark.parametrize("mode", [0, 1, 5])
def test_plot_mode_shape(rig, mode):
    """Mode shapes along z (m): rigid, lateral and torsional modes."""
    res = modal(rig, 4000 * RPM, n_modes=8)
    fig = plot_mode_shape(res, mode, rig)
    assert fig.axes[0].get_xlabel() == "Axial position z (m)"
    _render(fig)

"""Figure making shared by the plots: report-sized figures, order and natural-frequency marks.

Figures are :class:`matplotlib.figure.Figure` objects created without pyplot, so nothing
here needs a display or changes the global backend; saving renders through Agg.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from rubsim.atomic import atomic_path

#: Size of one report figure, inches: fits a Markdown page at 100 dpi without rescaling.
REPORT_FIGSIZE = (7.0, 4.2)
#: Resolution of saved figures, dots per inch.
REPORT_DPI = 110
RUN_COLOUR = "tab:red"
BASELINE_COLOUR = "tab:blue"
ORDER_COLOUR = "0.45"
NATURAL_COLOUR = "tab:green"


#: Fixed margins, inches (left, right, bottom, top): room for tick labels, an axis label and
#: a title. Fixed margins render several times faster than a layout engine.
MARGINS_IN = (0.85, 0.2, 0.6, 0.45)


def new_figure(figsize: tuple[float, float] = REPORT_FIGSIZE) -> tuple[Figure, Axes]:
    """A figure with one axes, fixed margins, readable fonts.

    Parameters
    ----------
    figsize : tuple of float
        Width and height, inches.

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : matplotlib.axes.Axes
    """
    fig = Figure(figsize=figsize)
    width, height = figsize
    left, right, bottom, top = MARGINS_IN
    fig.subplots_adjust(
        left=left / width, right=1 - right / width, bottom=bottom / height, top=1 - top / height
    )
    ax = fig.add_subplot()
    ax.grid(True, alpha=0.3)
    ax.tick_params(labelsize=9)
    return fig, ax


def figure_axes(
    ax: Axes | None, figsize: tuple[float, float] = REPORT_FIGSIZE
) -> tuple[Figure, Axes]:
    """The axes to draw on: ``ax`` and its figure, or a new report figure when ``ax`` is None.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Axes given by the caller (drawn on as they are), or None.
    figsize : tuple of float
        Width and height of a new figure, inches.

    Returns
    -------
    fig : matplotlib.figure.Figure
    ax : matplotlib.axes.Axes
    """
    if ax is not None:
        return ax.figure, ax
    return new_figure(figsize)


#: Smallest gap between two mark labels, fraction of the axes width; closer labels are
#: dropped (the line stays), integer orders keeping theirs first.
LABEL_GAP = 0.035


def _labelled(positions: Sequence[float], priority: Sequence[int], lo: float, hi: float):
    """Indices of marks to label: inside [lo, hi], by priority, no two within LABEL_GAP."""
    taken: list[float] = []
    keep = []
    for i in sorted(range(len(positions)), key=lambda i: (priority[i], i)):
        u = (positions[i] - lo) / (hi - lo)
        if 0.0 <= u <= 1.0 and all(abs(u - v) >= LABEL_GAP for v in taken):
            taken.append(u)
            keep.append(i)
    return set(keep)


def mark_orders(ax: Axes, speed_hz: float, orders: Sequence[float], scale: float = 1.0) -> None:
    """Dotted vertical lines at ``order × speed_hz × scale``, labelled "1X", "2X", "½X" above.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes with frequency (Hz) on x; its x-limits must be set already.
    speed_hz : float
        Shaft speed, Hz.
    orders : sequence of float
        Orders to mark; lines off the x-range are skipped.
    scale : float
        -1 on the reverse half of a full spectrum.
    """
    lo, hi = ax.get_xlim()
    positions = [o * speed_hz * scale for o in orders]
    priority = [0 if np.isclose(o, round(o)) else 1 for o in orders]
    labelled = _labelled(positions, priority, lo, hi)
    for i, (order, f) in enumerate(zip(orders, positions, strict=True)):
        if not lo <= f <= hi:
            continue
        ax.axvline(f, color=ORDER_COLOUR, lw=0.8, ls=":", zorder=0)
        if i in labelled:
            ax.text(
                f,
                1.005,
                order_label(order),
                transform=ax.get_xaxis_transform(),
                ha="center",
                va="bottom",
                fontsize=8,
                color=ORDER_COLOUR,
            )


def mark_natural_frequencies(ax: Axes, frequencies_hz: Sequence[float] | None) -> None:
    """Dashed vertical lines at the given natural frequencies, labelled with their value.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes with frequency (Hz) on x; its x-limits must be set already.
    frequencies_hz : sequence of float or None
        Natural frequencies, Hz; None or empty marks nothing.
    """
    if not frequencies_hz:
        return
    lo, hi = ax.get_xlim()
    labelled = _labelled(list(frequencies_hz), [0] * len(frequencies_hz), lo, hi)
    for i, f in enumerate(frequencies_hz):
        if not lo <= f <= hi:
            continue
        ax.axvline(f, color=NATURAL_COLOUR, lw=0.9, ls="--", zorder=0)
        if i in labelled:
            ax.text(
                f,
                0.97,
                f"{f:.5g} Hz",
                transform=ax.get_xaxis_transform(),
                rotation=90,
                ha="right",
                va="top",
                fontsize=7,
                color=NATURAL_COLOUR,
            )


def order_label(order: float) -> str:
    """Label of a shaft order: "1X", "2X", "½X", "⅓X", or "1.5X" for other fractions.

    Parameters
    ----------
    order : float
        Shaft order (cycles per revolution).
    """
    special = {0.5: "½X", 1.0 / 3.0: "⅓X", 0.25: "¼X"}
    for value, text in special.items():
        if np.isclose(order, value):
            return text
    return f"{order:g}X" if not np.isclose(order, round(order)) else f"{round(order)}X"


def positive_floor(amplitude: np.ndarray, decades: float = 5.0) -> float:
    """Lower y-limit for a log amplitude axis: ``decades`` below the largest value.

    Parameters
    ----------
    amplitude : ndarray
        Amplitudes shown, any unit.
    decades : float
        Decades of range below the largest value.
    """
    top = float(np.nanmax(amplitude)) if np.size(amplitude) else 1.0
    return top * 10.0 ** (-decades) if top > 0 else 1e-12


_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def power_of_ten_label(value: float, pos: int | None = None) -> str:
    """Tick label of a log axis: "10⁻³" at a decade, the value in ``%.3g`` between decades.

    Unicode superscripts give the same text as matplotlib's default "$10^{-3}$" without its
    mathtext parser, which costs more than the rest of a report figure.

    Parameters
    ----------
    value : float
        Tick value.
    pos : int, optional
        Tick position (unused; the matplotlib formatter signature).
    """
    if not value > 0 or not math.isfinite(value):
        return ""
    exponent = math.log10(value)
    if abs(exponent - round(exponent)) < 1e-9:
        return "10" + str(round(exponent)).translate(_SUPERSCRIPT)
    return f"{value:.3g}"


def plain_log_labels(fig: Figure) -> None:
    """Label every log axis of ``fig`` with :func:`power_of_ten_label` (no mathtext).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A drawn figure, before it is saved.
    """
    from matplotlib.ticker import FuncFormatter

    for ax in fig.axes:
        for axis, scale in ((ax.xaxis, ax.get_xscale()), (ax.yaxis, ax.get_yscale())):
            if scale == "log":
                axis.set_major_formatter(FuncFormatter(power_of_ten_label))


def save_figure(fig: Figure, path: str | Path, dpi: int = REPORT_DPI) -> Path:
    """Write ``fig`` as PNG atomically (temporary file in the folder, then ``os.replace``).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        Target file; its folder is created if missing.
    dpi : int
        Resolution, dots per inch.

    Returns
    -------
    Path
        The written file.
    """
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    return Path(path)

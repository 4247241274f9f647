"""Figures of a sweep dataset: regime map, bifurcation diagram, waterfall over speed.

Each function takes the Dataset of :func:`rubsim.sweep.open_sweep` and an optional
``ax`` (a :class:`matplotlib.axes.Axes` to draw on; a new report-sized figure otherwise) and
returns the Axes. Points not run are left blank, failed points are marked with a grey x.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from rubsim.sweep.regimes import CONTACT_REGIMES
from rubsim.units import UM, rpm_to_hz

#: One colour per contact regime (the legend lists only those present).
REGIME_COLOURS = {
    "no_contact": "#d9d9d9",
    "partial_rub": "#fdae61",
    "continuous_1x": "#2b83ba",
    "full_annular_rub": "#1a9641",
    "backward_whirl": "#d7191c",
    "dry_whip": "#7b3294",
}
#: Marker drawn over points whose motion is not periodic.
MOTION_MARKERS = {"quasi_periodic": "o", "chaotic": "*"}


def _ax(ax, figsize=(7.0, 4.6)):
    if ax is not None:
        return ax
    from rubsim.plots.figures import new_figure

    return new_figure(figsize)[1]


def varied(ds) -> list[str]:
    """Names of the varied parameters, in the order given."""
    return json.loads(ds.attrs["varied"])


def _scale(ds, name: str) -> tuple[float, str]:
    """Display factor and label of a parameter: rpm, µm for lengths, else SI."""
    unit = ds[name].attrs.get("units", "")
    if unit == "m":
        return 1.0 / UM, f"{name}, µm"
    return 1.0, f"{name}, {unit}" if unit else name


def _flat(ds, names: list[str]):
    """The points as flat arrays: each parameter's value, regime, motion, status."""
    if ds.attrs["design"] == "grid":
        flat = ds[["contact_regime", "motion", "status"]].stack(flat=names)
        cols = {n: np.asarray(flat[n].values, float) for n in names}
    else:
        flat = ds
        cols = {n: np.asarray(ds[n].values, float) for n in names}
    return (cols, np.asarray(flat["contact_regime"].values).ravel(),
            np.asarray(flat["motion"].values).ravel(), np.asarray(flat["status"].values).ravel())


def regime_map(ds, x: str | None = None, y: str | None = None, ax=None):
    """Contact regime of every point over two parameters (one: a strip over it).

    Colours: :data:`REGIME_COLOURS`; a circle marks quasi-periodic, a star chaotic motion
    (:mod:`rubsim.sweep.regimes`). Further varied parameters, if any, are drawn at their first
    value.
    """
    names = varied(ds)
    x = x or names[0]
    y = y if y is not None else (next((n for n in names if n != x), None))
    if ds.attrs["design"] == "grid":
        rest = {n: 0 for n in names if n not in (x, y)}
        ds = ds.isel(rest) if rest else ds
        shown = [n for n in (x, y) if n is not None]
    else:
        shown = [n for n in (x, y) if n is not None]
    ax = _ax(ax)
    cols, regime, motion, status = _flat(ds, shown)
    fx, lx = _scale(ds, x)
    px = cols[x] * fx
    if y is not None:
        fy, ly = _scale(ds, y)
        py = cols[y] * fy
    else:
        py, ly = np.zeros_like(px), ""
    size = 3000.0 / max(len(px), 1) ** 0.8 + 20
    for name in CONTACT_REGIMES:
        sel = (regime == name) & (status == 1)
        if sel.any():
            ax.scatter(px[sel], py[sel], s=size * 3, marker="s", color=REGIME_COLOURS[name],
                       edgecolors="none", label=f"{name.replace('_', ' ')} ({sel.sum()})")
    for name, marker in MOTION_MARKERS.items():
        sel = (motion == name) & (status == 1)
        if sel.any():
            ax.scatter(px[sel], py[sel], s=size, marker=marker, facecolors="none" if
                       marker == "o" else "k", edgecolors="k", linewidths=0.8,
                       label=f"{name.replace('_', '-')} ({sel.sum()})")
    bad = status == 2
    if bad.any():
        ax.scatter(px[bad], py[bad], s=size, marker="x", color="0.4",
                   label=f"failed ({bad.sum()})")
    ax.set_xlabel(lx)
    if y is not None:
        ax.set_ylabel(ly)
    else:
        ax.set_yticks([])
    ax.legend(fontsize=7, loc="best", framealpha=0.8, markerscale=0.6)
    ax.set_title(f"{ds.attrs.get('rig', '')}: contact regime", fontsize=10)
    return ax


def bifurcation(ds, parameter: str | None = None, axis: str = "x", ax=None):
    """Poincaré samples (once per revolution) of the seal orbit against one parameter.

    A periodic point shows as many dots as its period; quasi-periodic and chaotic points a
    spread. Other varied parameters are drawn at their first value.
    """
    names = varied(ds)
    parameter = parameter or ("speed" if "speed" in names else names[0])
    ax = _ax(ax)
    p = ds["poincare"].sel(axis=axis)
    if ds.attrs["design"] == "grid":
        rest = {n: 0 for n in names if n != parameter}
        p = p.isel(rest) if rest else p
        values = np.asarray(ds[parameter].values, float)
        samples = np.asarray(p.transpose(parameter, "revolution").values)
    else:
        values = np.asarray(ds[parameter].values, float)
        samples = np.asarray(p.transpose("point", "revolution").values)
    f, label = _scale(ds, parameter)
    xs = np.repeat(values * f, samples.shape[1])
    ys = samples.ravel()
    ok = np.isfinite(ys)
    ax.plot(xs[ok], ys[ok], ",k" if ok.sum() > 20000 else ".k", markersize=2)
    ax.set_xlabel(label)
    ax.set_ylabel(f"seal orbit {axis} once per revolution, µm")
    ax.set_title(f"{ds.attrs.get('rig', '')}: bifurcation diagram", fontsize=10)
    return ax


def waterfall(ds, decades: float = 3.0, ax=None):
    """Full spectra of the seal orbit over the swept speed (forward > 0 Hz, backward < 0 Hz),
    log colour scale over ``decades``, with the ½X, 1X, 2X, 3X lines of each side.

    Needs ``speed`` among the varied parameters of a grid; other parameters at their first
    value.
    """
    from matplotlib.colors import LogNorm

    names = varied(ds)
    if "speed" not in names or ds.attrs["design"] != "grid":
        raise ValueError("a waterfall needs a grid over speed (--vary speed=...)")
    rest = {n: 0 for n in names if n != "speed"}
    spec = ds["spectrum"].isel(rest) if rest else ds["spectrum"]
    spec = spec.transpose("speed", "frequency")
    speed = np.asarray(ds["speed"].values, float)
    freq = np.asarray(ds["frequency"].values, float)
    amp = np.asarray(spec.values, float)
    ax = _ax(ax)
    top = float(np.nanmax(amp)) if np.isfinite(amp).any() and np.nanmax(amp) > 0 else 1.0
    shown = np.where(amp > 0, amp, np.nan)
    mesh = ax.pcolormesh(freq, speed, shown, shading="nearest", cmap="viridis",
                         norm=LogNorm(vmin=top * 10 ** -decades, vmax=top))
    ax.figure.colorbar(mesh, ax=ax, label="amplitude, µm")
    for order in (0.5, 1, 2, 3):
        for sign in (1, -1):
            ax.plot(sign * order * rpm_to_hz(speed), speed, color="w", lw=0.6, ls=":",
                    alpha=0.8)
    ax.set_xlim(freq[0], freq[-1])
    ax.set_xlabel("frequency, Hz (< 0 backward whirl)")
    ax.set_ylabel("speed, rpm")
    ax.set_title(f"{ds.attrs.get('rig', '')}: full-spectrum waterfall (dotted: ±½X, 1X, 2X, "
                 "3X)", fontsize=10)
    return ax


def write_figures(ds, folder: str | Path) -> list[Path]:
    """The regime map, the bifurcation diagram and (over a speed grid) the waterfall, as PNG."""
    from rubsim.plots.figures import new_figure, save_figure

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    draw = [("regime_map.png", regime_map), ("bifurcation.png", bifurcation)]
    if "speed" in varied(ds) and ds.attrs["design"] == "grid":
        draw.append(("waterfall.png", waterfall))
    for name, func in draw:
        fig, ax = new_figure((7.0, 4.6))
        func(ds, ax=ax)
        written.append(save_figure(fig, folder / name))
    return written

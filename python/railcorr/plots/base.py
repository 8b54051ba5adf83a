"""What every figure module shares: the Figures container, one-line reasons for a figure that
cannot be drawn, saving, and the marks of the track's zones along the distance axis.

Figures are ``matplotlib.figure.Figure`` objects made without pyplot: no display, no global
state (safe in Dask worker threads, and shown as they are in a notebook).
"""

from __future__ import annotations

import base64
import io
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import xarray as xr
from matplotlib.figure import Figure

from railcorr import scenario
from railcorr.scenario import track_zones

DPI = 120


class NotDrawable(Exception):  # noqa: N818 - a reason, not a failure
    """A figure the Dataset does not hold the data for; the message says why, in one line."""


@dataclass
class Figures:
    """The figures drawn from one Dataset, by name, and those skipped with the reason."""

    drawn: list[tuple[str, Figure]] = field(default_factory=list)
    skipped: list[tuple[str, str]] = field(default_factory=list)
    captions: dict[str, str] = field(default_factory=dict)
    paths: list[Path] = field(default_factory=list)
    # The PNG of each figure written by `save`, by name (the report embeds these rather than
    # rendering every figure a second time).
    png: dict[str, bytes] = field(default_factory=dict)

    def save(self, out: Path) -> list[Path]:
        """Writes every figure as OUT/NAME.png; returns the paths."""
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        paths = []
        for name, fig in self.drawn:
            p = out / f"{name}.png"
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=DPI)
            self.png[name] = buf.getvalue()
            p.write_bytes(self.png[name])
            paths.append(p)
        self.paths = paths
        return paths

    def png_base64(self, name: str, fig: Figure) -> str:
        """Figure `name` as a base64 PNG: the one `save` wrote, else rendered now."""
        if name in self.png:
            return base64.b64encode(self.png[name]).decode("ascii")
        return png_base64(fig)


def collect(ds: xr.Dataset, makers: list[tuple[str, Callable[[xr.Dataset], Figure]]]) -> Figures:
    """Draws each (name, function) of `makers`; a NotDrawable goes to `skipped`."""
    figs = Figures()
    for name, make in makers:
        try:
            figs.drawn.append((name, make(ds)))
        except NotDrawable as e:
            figs.skipped.append((name, str(e)))
            continue
        doc = " ".join((make.__doc__ or "").split())
        figs.captions[name] = doc
    return figs


def new_figure(nrows: int = 1, ncols: int = 1, size=(9.0, 5.0), **kw):
    """A Figure (constrained layout) and its axes."""
    fig = Figure(figsize=size, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=True, **kw)
    return fig, axes


def png_base64(fig: Figure) -> str:
    """The figure as a base64 PNG, for a self-contained HTML page."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def scenario_of(ds: xr.Dataset) -> dict:
    """The scenario stored in a results file (a dict, SI units)."""
    if "scenario" not in ds.attrs:
        raise NotDrawable("the file holds no scenario")
    return json.loads(ds.attrs["scenario"])


ZONE_STYLE = {
    "tangent": "#ffffff",
    "transition": "#f0f0f0",
    "circular curve": "#e3eef9",
}


def mark_zones(ax, ds: xr.Dataset, label: bool = True) -> None:
    """Shades the tangent, transition and circular curve behind a plot against distance along
    the track and hatches the wear zone, naming each at the top of the axes where it is seen.
    Call after plotting (the x limits are those of the data)."""
    sc = scenario_of(ds)
    lo, hi = ax.get_xlim()
    trans = ax.get_xaxis_transform()
    for name, a, b in track_zones(sc):
        if b <= lo or a >= hi:
            continue
        ax.axvspan(a, b, color=ZONE_STYLE[name], zorder=-10, lw=0)
        if label and min(b, hi) - max(a, lo) > 0.08 * (hi - lo):
            ax.text(
                0.5 * (max(a, lo) + min(b, hi)),
                0.98,
                name,
                transform=trans,
                ha="center",
                va="top",
                fontsize=7,
                color="0.35",
            )
        elif label and lo < a < hi:
            ax.text(a, 0.98, f" {name} ", transform=trans, fontsize=7, va="top", color="0.35")
    wz0, wz1 = wear_zone(ds)
    if wz1 > lo and wz0 < hi:
        ax.axvspan(wz0, wz1, color="#f0a040", alpha=0.18, lw=0, zorder=-5)
        for x in (wz0, wz1):
            ax.axvline(x, color="#d08030", lw=0.8, zorder=-4)
        if label:
            ax.text(
                max(wz0, lo),
                0.91,
                " wear zone",
                transform=trans,
                fontsize=7,
                va="top",
                ha="left",
                color="#a05010",
            )
    ax.set_xlim(lo, hi)


def wear_zone(ds: xr.Dataset) -> tuple[float, float]:
    """Start and end of the wear zone (m along the track)."""
    if "wear_zone_start" in ds.attrs:
        return float(ds.attrs["wear_zone_start"]), float(ds.attrs["wear_zone_end"])
    s0, s1 = scenario.wear_zone(scenario_of(ds))
    return float(s0), float(s1)

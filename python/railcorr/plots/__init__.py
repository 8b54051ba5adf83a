"""Figures of railcorr results. Every figure function takes only a Dataset — a results file as
railcorr writes it, or what ``railcorr.run``, ``railcorr.receptance``, ``railcorr.sweep`` ...
return — and returns a ``matplotlib.figure.Figure``, or raises ``NotDrawable`` saying in one
line why the Dataset cannot give it.

``figures(ds)`` draws every figure of the Dataset's kind (its ``kind`` attribute) and ``save``
writes them as PNG files. A new kind of results is one module here with a function
``figures(ds) -> Figures`` (see ``base.collect``) and one line in ``MODULES``.
"""

from __future__ import annotations

import importlib
from pathlib import Path

import xarray as xr

from railcorr.errors import RailcorrError
from railcorr.plots.base import Figures, NotDrawable, png_base64
from railcorr.results import kind_of

MODULES = {
    "passage": "railcorr.plots.passage",
    "receptance": "railcorr.plots.receptance",
    "contact": "railcorr.plots.contact",
    "sweep": "railcorr.plots.sweep",
    "evolution": "railcorr.plots.evolution",
    "growth": "railcorr.plots.growth",
}
"""The figure module of each kind of results."""


def figures(ds: xr.Dataset, kind: str | None = None) -> Figures:
    """Every figure of the Dataset that its data allows (and, for the others, why not)."""
    kind = kind or kind_of(ds)
    if kind not in MODULES:
        raise RailcorrError(
            f'results of kind "{kind}": no figures yet (figures exist for '
            + ", ".join(MODULES)
            + ")"
        )
    return importlib.import_module(MODULES[kind]).figures(ds)


def save(ds: xr.Dataset, out: str | Path, kind: str | None = None) -> Figures:
    """Draws the figures of `ds` and writes them as OUT/NAME.png; returns the Figures (the
    files in ``Figures.paths``)."""
    figs = figures(ds, kind)
    figs.save(Path(out))
    return figs


__all__ = ["MODULES", "Figures", "NotDrawable", "figures", "png_base64", "save"]

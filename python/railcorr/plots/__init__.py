"""Figures of railcorr results. Every figure function takes only a Dataset — a results file as
railcorr writes it, or what ``railcorr.run``, ``railcorr.receptance``, ``railcorr.sweep`` ...
return — and returns a ``matplotlib.figure.Figure``, or raises ``NotDrawable`` saying in one
line why the Dataset cannot give it.

``figures(ds)`` draws every figure of the Dataset's kind (its ``kind`` attribute) and ``save``
writes them as PNG files. A new kind of results is one module here with a function
``figures(ds) -> Figures`` (see ``base.collect``), named in ``railcorr.results.KINDS``.
"""

from __future__ import annotations

import importlib
from pathlib import Path

import xarray as xr

from railcorr.errors import RailcorrError
from railcorr.plots.base import Figures, NotDrawable, png_base64
from railcorr.results import KINDS, kind_of


def figures(ds: xr.Dataset, kind: str | None = None) -> Figures:
    """Every figure of the Dataset that its data allows (and, for the others, why not)."""
    kind = kind or kind_of(ds)
    if kind not in KINDS:
        raise RailcorrError(
            f'results of kind "{kind}": not a kind of railcorr results (kinds: '
            + ", ".join(KINDS)
            + ")"
        )
    return importlib.import_module(KINDS[kind].figures).figures(ds)


def save(ds: xr.Dataset, out: str | Path, kind: str | None = None) -> Figures:
    """Draws the figures of `ds` and writes them as OUT/NAME.png; returns the Figures (the
    files in ``Figures.paths``)."""
    figs = figures(ds, kind)
    figs.save(Path(out))
    return figs


__all__ = ["Figures", "NotDrawable", "figures", "png_base64", "save"]

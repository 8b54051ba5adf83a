"""Time histories of a results file as CSV tables, for Matlab, Excel and the scripts of other
multibody codes: one file per variable, its samples in rows (``time`` in s and ``distance`` in
m first), one column per entry of its other dimensions (wheel, patch, wheelset, passage, ...)
named by the coordinate values, with the unit in each column's name; values written with 17
significant digits, so that reading the file back gives the same doubles."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from railcorr.errors import RailcorrError


def time_histories(ds: xr.Dataset) -> list[str]:
    """The variables of `ds` over its ``time`` dimension (not the coordinates), in file order."""
    return [v for v in ds.data_vars if "time" in ds[v].dims]


def _columns(da: xr.DataArray) -> tuple[list[str], np.ndarray]:
    """Column names and the (time, columns) array of one variable."""
    others = [d for d in da.dims if d != "time"]
    da = da.transpose("time", *others)
    unit = da.attrs.get("units", "")
    suffix = f" [{unit}]" if unit else ""
    if not others:
        return [f"{da.name}{suffix}"], da.values.reshape(-1, 1)
    labels = [
        [
            f"{d}{v}" if np.issubdtype(np.asarray(da[d]).dtype, np.number) else str(v)
            for v in (da[d].values if d in da.coords else range(da.sizes[d]))
        ]
        for d in others
    ]
    names = [f"{da.name}_{'_'.join(c)}{suffix}" for c in itertools.product(*labels)]
    return names, da.values.reshape(da.sizes["time"], -1)


def to_csv(ds: xr.Dataset, out: str | Path, variables: Sequence[str] | None = None) -> list[Path]:
    """Writes each time history of `ds` (or those named in `variables`) to ``OUT/NAME.csv`` and
    returns the paths. A name that is not a time history of the file is refused in one line
    naming the ones it has."""
    have = time_histories(ds)
    if not have:
        raise RailcorrError("the file has no time histories (no variable over time) to export")
    names = list(have if variables is None else variables)
    unknown = [v for v in names if v not in have]
    if unknown:
        raise RailcorrError(
            f"--variables {','.join(unknown)}: not a time history of this file; it has "
            + ", ".join(have)
        )
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t = ds["time"].values
    lead = [("time [s]", t)]
    if "distance" in ds.coords and ds["distance"].dims == ("time",):
        lead.append(("distance [m]", ds["distance"].values))
    paths = []
    for v in names:
        cols, data = _columns(ds[v])
        table = np.column_stack([c for _, c in lead] + [data])
        header = ",".join([n for n, _ in lead] + cols)
        path = out / f"{v}.csv"
        np.savetxt(path, table, delimiter=",", header=header, comments="", fmt="%.17g")
        paths.append(path)
    return paths

"""Figures of an evolution (paper Section 3.2 and the wear of Section 3.1): the wear patterns over
the rail surface with and without their constant part (Figs. 17, 18, 22, 23), the maximum
undulatory wear depth along the rail per wheel (Figs. 16, 19), its depth over the passages and
its shift along the rail (S_w), the stick/slip areas, normal load and frictional work along the
wear zone (Figs. 14, 15), and the normal loads and their spectra in the first and last passages
(Figs. 20, 21).

Depths are material removed (> 0; in µm, nm or pm, whichever suits the figure's largest);
x is along the rail (m from the track start, or mm from the start of the wear zone for the
close views), y across the rail head on the rail profile's coordinate (mm, gauge side < 0).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railcorr.errors import RailcorrError
from railcorr.evolution import (
    RAIL_OF_WHEEL,
    max_undulatory_depth,
    undulatory,
    wave_depth,
    wave_shift,
    worn_part,
)
from railcorr.passage import linear_spectrum
from railcorr.plots.base import Figures, NotDrawable, collect, new_figure, scenario_of, wear_zone

WHEELS = {
    1: "wheel 1 (leading, high rail)",
    2: "wheel 2 (leading, low rail)",
    3: "wheel 3 (trailing, high rail)",
    4: "wheel 4 (trailing, low rail)",
}
CLOSE = 0.15
"""Length (m) of the close views from the start of the wear zone (the paper's 150 mm)."""


def depth_unit(*arrays) -> tuple[float, str]:
    """The scale and name of the depth unit for values of these sizes (m): µm, nm or pm."""
    m = max((float(np.nanmax(np.abs(np.asarray(a)))) for a in arrays if np.size(a)), default=0.0)
    if not np.isfinite(m) or m >= 1e-7:
        return 1e6, "µm"
    if m >= 1e-10:
        return 1e9, "nm"
    return 1e12, "pm"


def _need(ds: xr.Dataset, *names: str) -> None:
    if ds.sizes.get("passage", 0) < 1:
        raise NotDrawable("the file holds no complete passage")
    missing = [n for n in names if n not in ds]
    if missing:
        raise NotDrawable("the file holds no " + ", ".join(missing))


def _pick(ds: xr.Dataset, count: int = 3) -> list[int]:
    """Passages to show: the first, the last, and between them the paper's 10 (Fig. 18) or the
    middle one."""
    p = [int(x) for x in ds["passage"].values]
    if len(p) <= count:
        return p
    mid = 10 if 10 in p[1:-1] else p[len(p) // 2]
    return [p[0], mid, p[-1]]


YLABEL = "across the rail head y (mm)"


def _xlabel(wz0: float) -> str:
    return f"x from the start of the wear zone at {wz0:g} m (mm)"


def _close(ds: xr.Dataset) -> tuple[float, np.ndarray]:
    """Start of the wear zone (m) and the mask of the x points of its first CLOSE metres."""
    wz0, _ = wear_zone(ds)
    x = np.asarray(ds["x"])
    return wz0, (x >= wz0) & (x <= wz0 + CLOSE)


def _contour(
    fig,
    ax,
    da: xr.DataArray,
    title: str,
    symmetric: bool,
    x0: float | None = None,
    unit: tuple[float, str] = (1e6, "µm"),
) -> None:
    """Filled contours of a pattern (x, y) in `unit` (scale, name); x in m, or in mm from `x0`
    (m) if given."""
    from matplotlib.ticker import MaxNLocator

    x = np.asarray(da["x"])
    x = x if x0 is None else (x - x0) * 1e3
    y = np.asarray(da["y"]) * 1e3
    z = np.asarray(da.transpose("y", "x")) * unit[0]
    if not np.isfinite(z).any() or np.nanmax(np.abs(z)) == 0.0:
        ax.text(0.5, 0.5, "no wear", transform=ax.transAxes, ha="center", va="center")
        ax.set_title(title, fontsize=9)
        return
    if symmetric:
        v = float(np.nanmax(np.abs(z)))
        levels = MaxNLocator(nbins=16, symmetric=True).tick_values(-v, v)
        cmap = "RdBu_r"
    else:
        levels = MaxNLocator(nbins=16).tick_values(float(np.nanmin(z)), float(np.nanmax(z)))
        cmap = "viridis"
    cs = ax.contourf(x, y, z, levels=levels, cmap=cmap)
    fig.colorbar(cs, ax=ax, label=f"depth ({unit[1]})")
    ax.set_title(title, fontsize=9)


def _band(da: xr.DataArray) -> xr.DataArray:
    """The part of a pattern (..., x, y) across the head where there is wear (the running band,
    with a margin): the contours are drawn there."""
    w = np.abs(np.asarray(da.transpose(..., "y")))
    ymask = w.reshape(-1, w.shape[-1]).max(axis=0) > 0
    if not ymask.any():
        return da
    idx = np.nonzero(ymask)[0]
    lo, hi = max(0, idx[0] - 2), min(da.sizes["y"], idx[-1] + 3)
    return da.isel(y=slice(lo, hi))


def _stack(pats: dict, dim: str) -> xr.DataArray:
    """The patterns (on the same x, y) stacked along ``dim``, for the band they share. The
    combining options are given, not left to xarray's defaults (which are changing): only the
    coordinates along ``dim`` are stacked, the others taken from the first pattern."""
    return xr.concat(
        list(pats.values()), dim=dim, coords="minimal", compat="override", join="outer"
    )


def _pattern_grid(ds: xr.Dataset, da_of, title: str, symmetric: bool, close: bool):
    fig, axes = new_figure(2, 2, size=(11, 7), sharex=True, sharey=True)
    wz0, m = _close(ds)
    pats = {w: da_of(w) for w in (1, 2, 3, 4)}
    if close and m.any():
        pats = {w: da.isel(x=np.nonzero(m)[0]) for w, da in pats.items()}
    # One band across the head for the four panels (they share y), one depth unit.
    band = _band(_stack(pats, "wheel"))["y"]
    unit = depth_unit(*pats.values())
    for ax, w in zip(axes.ravel(), (1, 3, 2, 4), strict=True):
        _contour(
            fig, ax, pats[w].sel(y=band), WHEELS[w], symmetric, x0=wz0 if close else None, unit=unit
        )
    for ax in axes[-1]:
        ax.set_xlabel(_xlabel(wz0) if close else "distance along the track x (m)")
    for ax in axes[:, 0]:
        ax.set_ylabel(YLABEL)
    fig.suptitle(title, fontsize=10)
    return fig


def wear_patterns(ds: xr.Dataset):
    """Wear of the rail surface by each wheel in the first passage, constant and undulatory
    wear together, over the first 150 mm of the wear zone (paper Fig. 17: left column the high
    rail under wheels 1 and 3)."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    p0 = int(ds["passage"].values[0])
    return _pattern_grid(
        ds,
        lambda w: ds["wear_depth"].sel(passage=p0, wheel=w),
        f"Wear of passage {p0} by each wheel (constant + undulatory), first 150 mm of the wear "
        "zone (paper Fig. 17)",
        symmetric=False,
        close=True,
    )


def undulatory_wear_patterns(ds: xr.Dataset):
    """Undulatory wear of the first passage by each wheel: the constant wear (its mean along
    the rail at each y) taken off, over the first 150 mm of the wear zone."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    p0 = int(ds["passage"].values[0])
    return _pattern_grid(
        ds,
        lambda w: undulatory(ds["wear_depth"].sel(passage=p0, wheel=w)),
        f"Undulatory wear of passage {p0} by each wheel (constant part taken off), first 150 mm",
        symmetric=True,
        close=True,
    )


def _accumulated(ds: xr.Dataset, wheel: int) -> xr.DataArray:
    """Depth below the nominal surface of the rail under `wheel` after each passage: the initial
    irregularity (when the file has it) plus the wheel's own wear accumulated."""
    acc = ds["wear_depth"].sel(wheel=wheel).cumsum("passage")
    if "rail_initial_depth" in ds:
        init = ds["rail_initial_depth"]
        if "passage" in init.dims:
            init = init.isel(passage=0)
        acc = acc + init.sel(rail=RAIL_OF_WHEEL[wheel])
    return acc


def corrugation_evolution(ds: xr.Dataset):
    """The rail surface under wheel 1 after the first, a middle and the last passage, constant
    part taken off, over the first 150 mm of the wear zone (paper Fig. 18): the initial
    irregularity (if the file holds it) plus wheel 1's accumulated wear."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    ps = _pick(ds)
    fig, axes = new_figure(len(ps), 1, size=(10, 2.6 * len(ps) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    wz0, m = _close(ds)
    acc = _accumulated(ds, 1)
    pats = {p: undulatory(acc.sel(passage=p)) for p in ps}
    if m.any():
        pats = {p: da.isel(x=np.nonzero(m)[0]) for p, da in pats.items()}
    band = _band(_stack(pats, "passage"))["y"]
    unit = depth_unit(*pats.values())
    for ax, p in zip(axes, ps, strict=True):
        _contour(
            fig, ax, pats[p].sel(y=band), f"after passage {p}", symmetric=True, x0=wz0, unit=unit
        )
        ax.set_ylabel(YLABEL)
    axes[-1].set_xlabel(_xlabel(wz0))
    what = "initial irregularity + " if "rail_initial_depth" in ds else ""
    fig.suptitle(
        f"Rail surface under wheel 1 ({what}its accumulated wear), constant part taken off "
        "(paper Fig. 18)",
        fontsize=10,
    )
    return fig


def accumulated_wear_last(ds: xr.Dataset):
    """The rail surface under each wheel after the last passage (initial irregularity if held,
    plus that wheel's accumulated wear), constant part taken off, over the whole wear zone
    (paper Figs. 22, 23: long wavelengths such as the ~580 mm of the sleeper pitch show here)."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    last = int(ds["passage"].values[-1])
    return _pattern_grid(
        ds,
        lambda w: undulatory(_accumulated(ds, w).sel(passage=last)),
        f"Rail surface under each wheel after passage {last}, constant part taken off, whole "
        "wear zone (paper Figs. 22, 23)",
        symmetric=True,
        close=False,
    )


def max_undulatory_wear(ds: xr.Dataset):
    """Maximum undulatory wear depth along the rail caused by each wheel in the first passage:
    at each x the deepest wear across the head, its mean along the rail taken off (paper
    Fig. 16); the whole zone and its first 150 mm."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    p0 = int(ds["passage"].values[0])
    m = max_undulatory_depth(ds["wear_depth"].sel(passage=p0))
    wz0, close = _close(ds)
    x = np.asarray(ds["x"])
    fig, axes = new_figure(2, 1, size=(9, 6.5))
    scale, uname = depth_unit(m)
    for w in (1, 2, 3, 4):
        v = np.asarray(m.sel(wheel=w)) * scale
        axes[0].plot(x, v, lw=0.5, label=WHEELS[w])
        axes[1].plot((x[close] - wz0) * 1e3, v[close], lw=0.9, label=WHEELS[w])
    axes[0].set_xlabel("distance along the track x (m)")
    axes[1].set_xlabel(f"distance from the start of the wear zone at {wz0:g} m (mm)")
    for ax in axes:
        ax.set_ylabel(f"undulatory wear depth ({uname})")
        ax.legend(fontsize=7, ncol=2)
    axes[0].set_title(
        f"Maximum undulatory wear depth along the rail, passage {p0}, per wheel (paper Fig. 16)",
        fontsize=10,
    )
    return fig


def max_undulatory_wear_evolution(ds: xr.Dataset):
    """Maximum undulatory depth along the rail of the surface under wheel 1 (initial
    irregularity if held, plus wheel 1's accumulated wear) after the first, a middle and the last
    passage, over the first 150 mm of the wear zone (paper Fig. 19)."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    wz0, close = _close(ds)
    x = (np.asarray(ds["x"])[close] - wz0) * 1e3
    acc = _accumulated(ds, 1)
    fig, ax = new_figure(size=(9, 4.2))
    scale, uname = depth_unit(*(max_undulatory_depth(acc.sel(passage=p)) for p in _pick(ds)))
    if "rail_initial_depth" in ds:
        init = ds["rail_initial_depth"]
        init = init.isel(passage=0) if "passage" in init.dims else init
        v = np.asarray(max_undulatory_depth(init.sel(rail=1)))[close] * scale
        ax.plot(x, v, "k:", lw=0.9, label="initial irregularity")
    for p in _pick(ds):
        v = np.asarray(max_undulatory_depth(acc.sel(passage=p)))[close] * scale
        ax.plot(x, v, lw=0.9, label=f"after passage {p}")
    ax.set_xlabel(f"distance from the start of the wear zone at {wz0:g} m (mm)")
    ax.set_ylabel(f"undulatory depth ({uname})")
    ax.set_title(
        "Maximum undulatory depth under wheel 1, constant part taken off (paper Fig. 19)",
        fontsize=10,
    )
    ax.legend(fontsize=7)
    return fig


def wave_over_passages(ds: xr.Dataset):
    """Over the passages, per wheel: the peak-to-trough of the maximum undulatory wear depth
    each passage adds, and the shift along the rail of its wave from the first passage's
    (S_w, + forward)."""
    _need(ds, "wear_depth")
    ds = worn_part(ds)
    if ds.sizes["passage"] < 2:
        raise NotDrawable("one passage: no evolution over passages")
    p = np.asarray(ds["passage"])
    d = wave_depth(ds["wear_depth"])
    try:
        sh = wave_shift(ds)
    except RailcorrError as e:
        raise NotDrawable(str(e)) from None
    fig, axes = new_figure(2, 1, size=(9, 6.5), sharex=True)
    scale, uname = depth_unit(d)
    for w in (1, 2, 3, 4):
        axes[0].plot(p, np.asarray(d.sel(wheel=w)) * scale, marker="o", ms=3, label=WHEELS[w])
        axes[1].plot(p, np.asarray(sh.sel(wheel=w)) * 1e3, marker="o", ms=3, label=WHEELS[w])
    axes[0].set_ylabel(f"undulatory wear per passage,\npeak to trough ({uname})")
    axes[1].set_ylabel("shift of the wave S_w (mm)")
    axes[1].set_xlabel("passage")
    axes[0].set_title(
        "Undulatory wear of each passage and its shift along the rail (+: forward)", fontsize=10
    )
    axes[0].legend(fontsize=7, ncol=2)
    return fig


def contact_along_zone(ds: xr.Dataset):
    """Stick and slip areas, normal load and frictional work of wheels 1 and 3 (high rail) along
    the first 150 mm of the wear zone, first passage (paper Figs. 14, 15); tread and flange
    patches summed."""
    _need(ds, "stick_area", "slip_area", "zone_normal_load", "frictional_work")
    p0 = int(ds["passage"].values[0])
    wz0, _ = wear_zone(ds)
    zx = np.asarray(ds["zone_x"])
    m = (zx >= wz0) & (zx <= wz0 + CLOSE)
    xs = (zx[m] - wz0) * 1e3
    fig, axes = new_figure(3, 2, size=(11, 8), sharex=True)
    for j, w in enumerate((1, 3)):
        e = ds.sel(passage=p0, wheel=w)
        axes[0, j].plot(xs, np.asarray(e["stick_area"])[m] * 1e6, label="stick area")
        axes[0, j].plot(xs, np.asarray(e["slip_area"])[m] * 1e6, label="slip area")
        axes[1, j].plot(xs, np.asarray(e["zone_normal_load"])[m] / 1e3, color="C2")
        axes[2, j].plot(xs, np.asarray(e["frictional_work"])[m], color="C3")
        axes[0, j].set_title(WHEELS[w], fontsize=9)
        axes[-1, j].set_xlabel(f"distance from the start of the wear zone at {wz0:g} m (mm)")
    axes[0, 0].legend(fontsize=7)
    axes[0, 0].set_ylabel("area (mm²)")
    axes[1, 0].set_ylabel("normal load (kN)")
    axes[2, 0].set_ylabel("frictional work per\nrolling step (J)")
    fig.suptitle(f"Contact along the wear zone, passage {p0} (paper Figs. 14, 15)", fontsize=10)
    return fig


def _passage_view(ds: xr.Dataset, p: int) -> xr.Dataset:
    """The normal-load history of passage p as a passage-like Dataset (for the spectrum)."""
    v = ds[["normal_load", "wheelset_distance"]].sel(passage=p)
    v.attrs.update(ds.attrs)
    return v


def normal_load_passages(ds: xr.Dataset):
    """Normal load of wheel 1 on the high rail over the first 150 mm of the wear zone in the
    first passage, the paper's 10th and 20th, and the last (paper Fig. 20)."""
    _need(ds, "normal_load", "wheelset_distance")
    wz0, _ = wear_zone(ds)
    s = np.asarray(ds["wheelset_distance"].sel(wheelset=1))
    m = (s >= wz0) & (s <= wz0 + CLOSE)
    if not m.any():
        raise NotDrawable("the leading wheelset does not run in the wear zone")
    p = [int(x) for x in ds["passage"].values]
    show = sorted({p[0], p[-1], *[q for q in (10, 20) if q in p]})
    fig, ax = new_figure(size=(9, 4.2))
    for q in show:
        ax.plot(
            (s[m] - wz0) * 1e3,
            np.asarray(ds["normal_load"].sel(passage=q, wheel=1))[m] / 1e3,
            lw=0.9,
            label=f"passage {q}",
        )
    ax.set_xlabel(
        f"distance of the leading wheelset from the start of the wear zone at {wz0:g} m (mm)"
    )
    ax.set_ylabel("normal load (kN)")
    ax.set_title(
        "Normal load of wheel 1 and the high rail over the passages (paper Fig. 20)", fontsize=10
    )
    ax.legend(fontsize=7)
    return fig


def normal_load_spectra(ds: xr.Dataset):
    """Linear spectrum of wheel 1's normal-load fluctuation over the wear zone in the first and
    the last passage (paper Fig. 21), with the sleeper-passing and corrugation-passing
    frequencies marked."""
    _need(ds, "normal_load", "wheelset_distance")
    sc = scenario_of(ds)
    p = [int(x) for x in ds["passage"].values]
    fig, ax = new_figure(size=(9, 4.2))
    for q, style in ((p[0], "-"), (p[-1], "--")) if len(p) > 1 else ((p[0], "-"),):
        try:
            f, a = linear_spectrum(_passage_view(ds, q), 1)
        except RailcorrError as e:
            fig.clear()
            raise NotDrawable(str(e)) from None
        ax.plot(f, a / 1e3, style, lw=0.8, label=f"passage {q}")
    v = sc["operation"]["speed"]
    ax.axvline(
        v / sc["sleeper"]["spacing"],
        color="0.5",
        ls=":",
        lw=0.9,
        label=f"sleeper passing v/l_s = {v / sc['sleeper']['spacing']:.0f} Hz",
    )
    if sc["corrugation"]["kind"] != "none" and sc["corrugation"]["depth"] > 0:
        f0 = v / sc["corrugation"]["wavelength"]
        ax.axvline(f0, color="k", ls="--", lw=0.7, label=f"corrugation passing v/λ = {f0:.0f} Hz")
    ax.set_xlim(0, 2000)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("amplitude (kN)")
    ax.set_title(
        "Linear spectrum of wheel 1's normal load in the wear zone, first and last "
        "passage (paper Fig. 21)",
        fontsize=10,
    )
    ax.legend(fontsize=7)
    return fig


def figures_of_one_passage(ds: xr.Dataset) -> Figures:
    """The wear figures of one passage (paper Section 3.1, Figs. 14-17): patterns, maximum
    undulatory depth, contact along the zone; of a passage Dataset with its wear, that of a
    passage of an evolution (DIR/passages/passage-NNNN.nc) or of a single passage
    (``railcorr.run``: its wear variables already have a passage dimension of length 1)."""
    import json

    from railcorr.evolution import PER_PASSAGE, evolution_dataset
    from railcorr.scenario import Scenario

    sc = Scenario(json.loads(ds.attrs["scenario"]))
    keep = [v for v in (*PER_PASSAGE, "wheelset_distance") if v in ds]
    part = ds[keep]
    if "passage" in part.dims:
        part = part.isel(passage=0, drop=True)
    one = evolution_dataset([part.assign_attrs(ds.attrs)], sc)
    return collect(
        one,
        [
            ("wear_patterns", wear_patterns),
            ("undulatory_wear_patterns", undulatory_wear_patterns),
            ("max_undulatory_wear", max_undulatory_wear),
            ("contact_along_zone", contact_along_zone),
        ],
    )


def figures(ds: xr.Dataset) -> Figures:
    """Every evolution figure the Dataset holds the data for."""
    return collect(
        ds,
        [
            ("wear_patterns", wear_patterns),
            ("undulatory_wear_patterns", undulatory_wear_patterns),
            ("max_undulatory_wear", max_undulatory_wear),
            ("contact_along_zone", contact_along_zone),
            ("corrugation_evolution", corrugation_evolution),
            ("max_undulatory_wear_evolution", max_undulatory_wear_evolution),
            ("accumulated_wear_last", accumulated_wear_last),
            ("wave_over_passages", wave_over_passages),
            ("normal_load_passages", normal_load_passages),
            ("normal_load_spectra", normal_load_spectra),
        ],
    )

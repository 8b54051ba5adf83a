"""Figures of a growth-rate spectrum (``railcorr growth``; docs/model.md "Growth-rate spectrum"):
the growth rate per one-third-octave band against wavelength and against the passing frequency
v / lambda, per wheel and per rail, the mean over the seeds with their spread; the phase (shift)
of the wear pattern; the track's frequencies marked (sleeper passing, pinned-pinned, receptance
peaks, coupled wheel/track resonances), named in the legend only. Bands that are not resolvable
are not drawn (the report says why).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from railcorr.growth import pinned_pinned_caveat, rate_scale, rate_unit
from railcorr.plots.base import Figures, NotDrawable, collect, new_figure

WHO = {
    "wheel": {
        1: "wheel 1 (leading, high rail)",
        2: "wheel 2 (leading, low rail)",
        3: "wheel 3 (trailing, high rail)",
        4: "wheel 4 (trailing, low rail)",
    },
    "rail": {1: "rail 1 (high)", 2: "rail 2 (low)"},
}

CURVES = ("C0", "C1", "C2", "C3")
"""Colours of the wheels' (and rails') curves, in order."""

MARKS = (
    # attribute, label, colour, line style: colours none of the curves' (CURVES)
    ("sleeper_passing_hz", "sleeper passing v / l_s", "0.3", ":"),
    ("pinned_pinned_vertical_hz", "vertical pinned-pinned (receptance)", "C5", "--"),
    ("pinned_pinned_closed_form_vertical_hz", "vertical pinned-pinned (closed form)", "C5", ":"),
    ("pinned_pinned_lateral_hz", "lateral pinned-pinned (receptance)", "C8", "--"),
    ("receptance_peaks_vertical_hz", "vertical receptance peaks", "C6", "-."),
    ("coupled_resonances_hz", "coupled wheel/track resonances", "C9", "-"),
)


def _need(ds: xr.Dataset) -> None:
    if "growth_mean" not in ds or ds.sizes.get("band", 0) == 0:
        raise NotDrawable("the file holds no growth rate per band")
    if not ds["resolvable"].values.astype(bool).any():
        raise NotDrawable("no band is resolvable (" + str(ds.attrs.get("resolution", "")) + ")")


def _marks(ax, ds: xr.Dataset, to_x) -> None:
    """The track's frequencies as vertical lines, converted to the axis by `to_x` (Hz -> x)."""
    lo, hi = ax.get_xlim()
    for attr, label, colour, ls in MARKS:
        if attr not in ds.attrs:
            continue
        fs = np.atleast_1d(np.asarray(ds.attrs[attr], dtype=float))
        xs = [to_x(f) for f in fs if np.isfinite(f) and f > 0]
        xs = [x for x in xs if min(lo, hi) <= x <= max(lo, hi)]
        if attr == "pinned_pinned_vertical_hz" and pinned_pinned_caveat(ds):
            label += ", coarse: see the summary"
        for i, x in enumerate(xs):
            ax.axvline(
                x,
                color=colour,
                ls=ls,
                lw=0.9,
                label=(f"{label}: " + ", ".join(f"{f:.0f}" for f in fs if f > 0) + " Hz")
                if i == 0
                else None,
            )
    ax.set_xlim(lo, hi)


def _spectrum(ds: xr.Dataset, who: str, against: str):
    _need(ds)
    sfx = "" if who == "wheel" else "_rail"
    ok = ds["resolvable"].values.astype(bool)
    p = ds["passage"].values[0]
    mean = ds[f"growth{sfx}_mean"].sel(passage=p)
    std = ds[f"growth{sfx}_std"].sel(passage=p)
    per_seed = ds[f"growth{sfx}"].sel(passage=p)
    k, e = rate_scale(ds)  # the summary's tables show the same scale
    lam = ds["band"].values
    x = lam * 1e3 if against == "wavelength" else ds["passing_frequency"].values
    fig, ax = new_figure(size=(9.0, 5.5))
    for i, w in enumerate(ds[who].values):
        c = CURVES[i]
        m = mean.sel({who: w}).values * k
        s = std.sel({who: w}).values * k
        ax.plot(x[ok], m[ok], "o-", color=c, lw=1.2, ms=4, label=WHO[who][int(w)])
        if np.isfinite(s[ok]).any():
            ax.fill_between(x[ok], (m - s)[ok], (m + s)[ok], color=c, alpha=0.15, lw=0)
        for sd in per_seed["seed"].values:
            ax.plot(
                x[ok],
                per_seed.sel({who: w, "seed": sd}).values[ok] * k,
                ".",
                color=c,
                ms=2.5,
                alpha=0.6,
            )
    ax.axhline(0.0, color="k", lw=0.7)
    ax.set_xscale("log")
    if against == "wavelength":
        ax.set_xlabel("wavelength λ, one-third-octave band centre (mm)")
        v = float(ds.attrs["speed"])
        _marks(ax, ds, lambda f: v / f * 1e3)
    else:
        ax.set_xlabel("passing frequency v / λ (Hz)")
        _marks(ax, ds, lambda f: f)
    ax.set_ylabel(f"growth rate, in {rate_unit(e)}")
    seeds = ds.sizes["seed"]
    ax.set_title(
        f"Growth rate of the roughness per passage, per {who}: in-phase wear / roughness per "
        f"band (> 0 grows)\nmean of {seeds} seed{'s' if seeds > 1 else ''}"
        + (" ± one standard deviation (band), each seed (dots)" if seeds > 1 else "")
        + f"; passage {p}; v = {float(ds.attrs['speed']) * 3.6:.0f} km/h",
        fontsize=9,
    )
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    return fig


def growth_wavelength(ds: xr.Dataset):
    """Growth rate per passage of each one-third-octave band against its wavelength, per wheel:
    mean over the seeds, the band their spread; the track's frequencies marked at v / f."""
    return _spectrum(ds, "wheel", "wavelength")


def growth_frequency(ds: xr.Dataset):
    """Growth rate per passage against the passing frequency v / λ, per wheel, with the
    sleeper-passing, pinned-pinned, receptance-peak and coupled-resonance frequencies."""
    return _spectrum(ds, "wheel", "frequency")


def growth_rail_wavelength(ds: xr.Dataset):
    """Growth rate per passage per rail (its two wheels' wear) against wavelength."""
    return _spectrum(ds, "rail", "wavelength")


def growth_rail_frequency(ds: xr.Dataset):
    """Growth rate per passage per rail against the passing frequency v / λ."""
    return _spectrum(ds, "rail", "frequency")


def phase(ds: xr.Dataset):
    """Phase of the wear relative to the roughness per band (pooled over the seeds) and the
    shift of the wear pattern along the rail it means (+: forward), per wheel."""
    _need(ds)
    ok = ds["resolvable"].values.astype(bool)
    p = ds["passage"].values[0]
    lam = ds["band"].values
    fig, (a1, a2) = new_figure(2, 1, size=(9.0, 6.5), sharex=True)
    for i, w in enumerate(ds["wheel"].values):
        ph = ds["phase_pooled"].sel(passage=p, wheel=w).values
        a1.plot(
            lam[ok] * 1e3,
            np.degrees(ph[ok]),
            "o-",
            color=CURVES[i],
            ms=4,
            label=WHO["wheel"][int(w)],
        )
        a2.plot(lam[ok] * 1e3, (-ph / (2 * np.pi) * lam)[ok] * 1e3, "o-", color=CURVES[i], ms=4)
    a1.axhline(0, color="k", lw=0.7)
    a2.axhline(0, color="k", lw=0.7)
    a1.set_ylabel("phase arg(W R*) (deg)")
    a2.set_ylabel("shift of the wear pattern (mm, + forward)")
    a2.set_xlabel("wavelength λ, band centre (mm)")
    a2.set_xscale("log")
    a1.set_title(
        "Phase of the wear per passage relative to the roughness (pooled over the seeds); "
        "0: in phase (troughs deepened), ±180°: levelled",
        fontsize=9,
    )
    a1.legend(fontsize=7)
    for a in (a1, a2):
        a.grid(True, which="both", alpha=0.3)
    return fig


def figures(ds: xr.Dataset) -> Figures:
    return collect(
        ds,
        [
            ("growth_wavelength", growth_wavelength),
            ("growth_frequency", growth_frequency),
            ("growth_rail_wavelength", growth_rail_wavelength),
            ("growth_rail_frequency", growth_rail_frequency),
            ("growth_phase", phase),
        ],
    )

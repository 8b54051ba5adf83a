"""The jin2006-evolution study (paper Section 3.2, Figs. 18-23) read off one or more
runs of ``railcorr run jin2006-evolution`` side by side with the paper.

    python studies/evolution_over_passages.py DIR [DIR ...]

DIR is a run directory (its ``results.nc``, or, while the run is still going, the passages
written so far in ``DIR/passages/passage-NNNN.nc``). For each run it prints:

- the wear per passage under each wheel (largest depth, the undulatory wear's peak-to-trough and
  its 30 mm harmonic against the initial corrugation's, in phase and in quadrature: the rate at
  which one passage levels out or deepens the corrugation) and the linear extrapolation to 30
  passages (Figs. 18-19);
- the rail surface under each wheel (initial irregularity of Eq. 30 + the wear before it) after
  passages 1, 10, 30 (as far as run): the peak-to-trough of its undulation in the wheel's running
  band and its 30 mm harmonic (Figs. 18-19);
- the normal load of wheel 1 along the wear zone: peak-to-trough and its 30 mm harmonic, last /
  first (Fig. 20, paper ~1/6);
- the peaks of the linear spectrum of wheel 1's normal load in the wear zone, f_A (20-80 Hz),
  f_B (500-1000 Hz), f_C (1200-1800 Hz), first and last passage (Fig. 21);
- the shift of the surface's 30 mm wave from the initial corrugation's under each wheel (Figs. 18,
  23; paper ~ +4 mm wheel 1, ~ -6 mm wheel 2, ~0 wheels 3, 4) and of each passage's wear wave;
- the component of the accumulated wear near the sleeper pitch (0.58-0.6 m, Fig. 22).

``--after P ...`` adds the surface and the load after simulated passages P (e.g. the same number
of real passages in runs of different ``passages_per_step``). ``--growth`` also prints, from the
first passage, the passages_per_step n at which 30 simulated
passages take the load amplitude to 1/6 (linear feedback, see docs/validation.md).
"""

from __future__ import annotations

import argparse
import glob
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr
from railcorr.evolution import RAIL_OF_WHEEL, evolution_dataset, worn_part
from railcorr.growth import _across, _surfaces
from railcorr.passage import linear_spectrum
from railcorr.scenario import Scenario

BAND = 0.2
"""Share of the wheel's largest constant wear (across the head) that marks its running band."""

CLOSE = 0.15
"""The paper's window of Figs. 18-20: the first 150 mm of the wear zone (m)."""

PAPER_RATIO = 1.0 / 6.0
"""Fig. 20: normal-load amplitude of wheel 1 after 30 passages over the first's."""


def load(run: Path) -> xr.Dataset:
    """The evolution Dataset of a run directory: results.nc if written, else the passages so far."""
    res = run / "results.nc"
    if res.exists():
        ds = xr.open_dataset(res).load()
        if ds.attrs.get("kind") == "evolution":
            return ds
    files = sorted(glob.glob(str(run / "passages" / "passage-*.nc")))
    if not files:
        raise SystemExit(f"{run}: no results.nc and no passages/passage-NNNN.nc yet")
    ps = [xr.open_dataset(f).load() for f in files]
    sc = Scenario(json.loads(ps[0].attrs["scenario"]))
    return evolution_dataset(ps, sc)


def harmonic(v: np.ndarray, x: np.ndarray, lam: float) -> complex:
    """Complex amplitude c of the harmonic of wavelength lam in v(x) (v ~ Re(c e^{-i k x}) + mean +
    trend), least squares: |c| is the amplitude (half the peak-to-trough of a pure wave)."""
    k = 2 * math.pi / lam
    a = np.column_stack([np.ones_like(x), x - x.mean(), np.cos(k * x), np.sin(k * x)])
    c = np.linalg.lstsq(a, v, rcond=None)[0]
    return complex(c[2], c[3])


def band_weights(ds: xr.Dataset) -> np.ndarray:
    """Across-head weights per wheel (wheel, y): its constant wear (mean along the rail, all
    passages) where it reaches BAND of its largest, else 0."""
    c = np.asarray(ds["wear_depth"].sum("passage").mean("x").transpose("wheel", "y"))
    return np.where(c >= BAND * c.max(axis=1, keepdims=True), c, 0.0)


def band_max(field: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Largest depth across the wheel's running band (w > 0) at each x of a field (..., x, y)."""
    return np.where(w > 0, field, -np.inf).max(-1)


def ptp_undulation(v: np.ndarray) -> float:
    return float(v.max() - v.min())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--growth", action="store_true", help="the n for the paper's 1/6")
    ap.add_argument(
        "--after",
        type=int,
        nargs="*",
        default=[],
        help="also print the surface and the load after these simulated passages",
    )
    a = ap.parse_args()
    for run in a.runs:
        report(run, a.growth, tuple(a.after))


def report(run: Path, growth: bool, after: tuple[int, ...] = ()) -> None:
    ds = load(run)
    sc = json.loads(ds.attrs["scenario"])
    z0, z1 = float(ds.attrs["wear_zone_start"]), float(ds.attrs["wear_zone_end"])
    # the worn part of the zone (railcorr.evolution.worn_part: one potential-area length in
    # from each end, where the wear tapers off), as the summary and the figures read it
    ds = worn_part(ds)
    n = int(ds.attrs.get("passages_per_step", sc["wear"]["passages_per_step"]))
    lam = float(sc["corrugation"]["wavelength"])
    passages = [int(p) for p in ds["passage"].values]
    x = np.asarray(ds["x"], dtype=float)
    y = np.asarray(ds["y"], dtype=float)
    print(
        f"== {run}: {len(passages)} simulated passages, passages_per_step {n} "
        f"({len(passages) * n} real), C_w {sc['wear']['coefficient']:g}, worn x "
        f"{x[0]:.4f}-{x[-1]:.4f} m"
    )
    s = _surfaces(ds, sc, x)
    w = band_weights(ds)  # (wheel, y)
    init = s["wheel_surface"][0]  # passage 1's surface: initial irregularity (+ wheel 1/2 wear
    # of passage 1 for wheels 3/4): use the pure initial below
    r0 = s["rail_surface"][0]  # (rail, x, y) initial irregularity
    print("-- band (y of the wheel's running band, mm):")
    for k in range(4):
        yy = y[w[k] > 0]
        print(f"   wheel {k + 1}: {yy.min() * 1e3:.1f} .. {yy.max() * 1e3:.1f}")
    del init

    # wear per passage (Fig. 19), harmonic vs the initial corrugation's
    print("-- wear per simulated passage, passage 1 (and last), per wheel:")
    print(
        "   wheel | max depth | undul. p-t (band max) | 30mm harm of wear / of initial "
        "(in phase, quadrature) | initial harm amp"
    )
    rates = {}
    for k in range(4):
        r = RAIL_OF_WHEEL[k + 1] - 1
        d0 = _across(r0[r], w[k])
        c0 = harmonic(d0, x, lam)
        for i in sorted({0, len(passages) - 1}):
            wv = s["wheel_wear"][i, k]
            dm = band_max(wv, w[k])
            dw = _across(wv, w[k])
            cw = harmonic(dw, x, lam)
            ratio = cw / c0
            if i == 0:
                rates[k] = ratio
            print(
                f"   {k + 1} p{passages[i]:>3} | {wv.max() * 1e9:8.3f} nm | "
                f"{ptp_undulation(dm - dm.mean()) * 1e9:7.3f} nm | "
                f"{ratio.real:+.3e} {ratio.imag:+.3e} | {abs(c0) * 1e6:.3f} um"
            )
    # the rail surface under each wheel after 1, 10, 30 passages (Figs. 18, 19, 23)
    print("-- surface under each wheel (initial + wear before it), undulation in its band:")
    print("   wheel | after | p-t of band-max depth (um) | 30mm harm amp (um) | shift (mm, +fwd)")
    for k in range(4):
        r = RAIL_OF_WHEEL[k + 1] - 1
        c0 = harmonic(_across(r0[r], w[k]), x, lam)
        rows = [("initial", r0[r])]
        acc = np.cumsum(s["rail_wear"][:, r], 0)  # the rail after each passage
        for q in sorted({1, 10, 20, 30, *after, passages[-1]}):
            if q in passages and q not in [p for p, _ in rows]:
                rows.append((q, r0[r] + acc[passages.index(q)]))
        for q, surf in rows:
            dm = band_max(surf, w[k])
            c = harmonic(_across(surf, w[k]), x, lam)
            sh = np.angle(c / c0) * lam / (2 * math.pi)
            print(
                f"   {k + 1} {str(q):>7} | {ptp_undulation(dm - dm.mean()) * 1e6:8.4f} | "
                f"{abs(c) * 1e6:8.4f} | {sh * 1e3:+7.3f}"
            )
    # shift of each passage's own wear wave (the wave the next passage adds)
    print(
        "-- position of each passage's wear wave relative to the initial corrugation's trough "
        "(mm, +: ahead), passages 1 and last:"
    )
    for k in range(4):
        r = RAIL_OF_WHEEL[k + 1] - 1
        c0 = harmonic(_across(r0[r], w[k]), x, lam)
        out = []
        for i in sorted({0, len(passages) - 1}):
            c = harmonic(_across(s["wheel_wear"][i, k], w[k]), x, lam)
            out.append(f"p{passages[i]} {np.angle(c / c0) * lam / (2 * math.pi) * 1e3:+.2f}")
        print(f"   wheel {k + 1}: " + ", ".join(out))

    # normal load of wheel 1 along the zone (Fig. 20)
    zx = np.asarray(ds["zone_x"], dtype=float)
    print(
        "-- normal load of wheel 1 along the wear zone (Fig. 20): p-t and 30 mm harmonic over the "
        f"first {CLOSE * 1e3:.0f} mm (the paper's window) and over the interior (0.3 m in from "
        "each end):"
    )
    nl = ds["zone_normal_load"].sel(wheel=1)
    windows = {
        "first": (zx >= z0) & (zx <= z0 + CLOSE),
        "interior": (zx >= z0 + 0.3) & (zx <= z1 - 0.3),
    }
    amp = {}
    for q in passages:
        v = np.asarray(nl.sel(passage=q), dtype=float)
        for name, win in windows.items():
            m = win & np.isfinite(v) & (v > 0)
            amp[q, name] = (float(v[m].max() - v[m].min()), abs(harmonic(v[m], zx[m], lam)))
    p0 = passages[0]
    for q in sorted({p0, *(p for p in (10, 20, 30, *after) if p in passages), passages[-1]}):
        parts = []
        for name in windows:
            a, a0 = amp[q, name], amp[p0, name]
            parts.append(
                f"{name}: p-t {a[0] / 1e3:6.3f} kN ({a[0] / a0[0]:.3f}), harm {a[1] / 1e3:6.3f} kN "
                f"({a[1] / a0[1]:.3f})"
            )
        print(f"   passage {q:>3}: " + "; ".join(parts))
    # spectra (Fig. 21)
    print("-- linear spectrum of wheel 1's normal load in the zone (Fig. 21):")
    bands = {"f_A": (20.0, 80.0), "f_B": (500.0, 1000.0), "f_C": (1200.0, 1800.0)}
    for q in sorted({p0, passages[-1]}):
        v = ds[["normal_load", "wheelset_distance"]].sel(passage=q)
        v.attrs.update(ds.attrs)
        f, sp = linear_spectrum(v, 1)
        parts = []
        for name, (lo, hi) in bands.items():
            mm = (f >= lo) & (f <= hi)
            j = int(np.argmax(sp[mm]))
            parts.append(f"{name} {f[mm][j]:.0f} Hz {sp[mm][j] / 1e3:.3f} kN")
        f2 = 2 * float(sc["operation"]["speed"]) / lam
        j2 = int(np.argmin(np.abs(f - f2)))
        parts.append(f"at 2 v/lambda = {f2:.0f} Hz {sp[j2] / 1e3:.3f} kN")
        print(f"   passage {q:>3}: " + "; ".join(parts))
    # sleeper pitch (Fig. 22)
    print(
        "-- long waves in wheel 1's accumulated wear (undulatory, band-weighted), last passage "
        "(Fig. 22):"
    )
    accw = _across(np.cumsum(s["wheel_wear"][:, 0], 0)[-1], w[0])
    for L in (0.58, 0.6):
        print(
            f"   {L * 1e3:.0f} mm harmonic amp {abs(harmonic(accw, x, L)) * 1e9:.4f} nm, "
            f"30 mm {abs(harmonic(accw, x, lam)) * 1e9:.4f} nm"
        )
    v = accw - np.polyval(np.polyfit(x, accw, 1), x)
    dx = float(np.median(np.diff(x)))
    hw = np.hanning(v.size)
    spec = np.abs(np.fft.rfft(v * hw, 8 * v.size)) * 2 / hw.sum()
    fq = np.fft.rfftfreq(8 * v.size, dx)
    mm = (fq > 1 / 1.6) & (fq < 1 / 0.2)
    j = int(np.argmax(spec[mm]))
    print(
        f"   largest component 0.2-1.6 m: wavelength {1 / fq[mm][j]:.3f} m, "
        f"{spec[mm][j] * 1e9:.4f} nm"
    )

    if growth:
        # linear feedback: the 30 mm harmonic of the surface under wheel 1 changes per real
        # passage by g (in phase part of the wear harmonic over the surface's, both rails' wheels
        # on the high rail); the load amplitude follows the surface's (linear dynamics).
        r = 0
        c0 = harmonic(_across(r0[r], w[0]), x, lam)
        cw = harmonic(_across(s["rail_wear"][0, r], w[0]), x, lam)
        g = (cw / c0).real / n  # per real passage
        step = 1 - PAPER_RATIO ** (1 / 30)
        print(
            f"-- growth of the 30 mm wave under wheel 1 (high rail, both wheels' wear), per real "
            f"passage: {g:+.4e} (in phase), {(cw / c0).imag / n:+.4e} (quadrature)"
        )
        if g < 0:
            print(
                f"   for (1 + n g)^30 = 1/6: n g = -{step:.4f}, n = {step / -g:.0f} "
                f"real passages per simulated one (exp: {math.log(6) / -g:.0f} real "
                f"passages in all)"
            )
        else:
            print("   the wear deepens the 30 mm wave: no n flattens it")
        # the same from the load itself (Fig. 20's criterion): the interior 30 mm harmonic of
        # wheel 1's load, its mean rate per real passage over the passages run
        if len(passages) > 1:
            a0, a1 = amp[p0, "interior"][1], amp[passages[-1], "interior"][1]
            rate = math.log(a1 / a0) / ((len(passages) - 1) * n)
            print(
                f"-- wheel 1's load harmonic (interior), passages {p0}-{passages[-1]}: "
                f"x{a1 / a0:.4f}, {rate:+.4e} per real passage (log)"
            )
            if rate < 0:
                total = math.log(PAPER_RATIO) / rate
                print(f"   1/6 after {total:.0f} real passages: n = {total / 30:.0f} for 30 steps")


if __name__ == "__main__":
    main()

"""The growth-rate spectrum's single-wavelength check on the default curve, with the
wheelbase term (docs/model.md "Single wavelength and the wheelbase"; docs/validation.md
"Growth-rate spectrum").

    python studies/single_wavelength_growth.py OUT [--wavelength 0.030] [--centre]
        [--spectrum GROWTH_NC] [--scenario jin2006-growth]

Runs ``railcorr.growth`` (antisymmetric: +R and -R, one passage each) on the scenario with a 1-D
cosine on both rails as a measured roughness (amplitude: the scenario's roughness spectrum's rms in
the band of the wavelength, times sqrt 2) at the wavenumbers k -+ pi / (2 l_b) (l_b = 2 l_t, the
bogie's wheelbase), and with ``--centre`` at k itself; each run's growth.nc goes to OUT (a run
already there is read back, not run again). Prints per wheel the growth rate (in-phase wear /
roughness a passage) of each run, the pair's mean A (the single-wavelength gain with the other
wheelset's contribution averaged out), the complex gains H (exact-wavenumber least squares), the
wheelbase term B' = -+(H(k - d) - H(k + d)) / 2i (upper sign for the leading wheels, 1 and 2) and,
with ``--centre``, the centre's gain predicted as A + B' against the one run; with ``--spectrum``
(a growth.nc of ``railcorr growth``) the band holding the wavelength: mean +- standard error over
its seeds, and (pair mean - band) / standard error.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np
import railcorr
import xarray as xr
from railcorr.growth import third_octave_bands
from railcorr.results import write_netcdf


def amplitude(sc: dict, wavelength: float) -> float:
    """sqrt 2 times the rms (m) of the scenario's roughness spectrum in the band of `wavelength`
    (its level L = L_ref + slope log10(lambda_c / lambda_ref) dB re 1 um at the band centre)."""
    r = sc["roughness"]
    b = third_octave_bands(r["wavelength_min"], r["wavelength_max"])
    c = float(b[np.argmin(np.abs(np.log(b[:, 0] / wavelength))), 0])
    level = r["level_reference"] + r["level_slope"] * math.log10(c / r["wavelength_reference"])
    return math.sqrt(2.0) * 1e-6 * 10.0 ** (level / 20.0)


def gain(ds: xr.Dataset, wheel: int, k: float) -> complex:
    """H = W / R at the exact wavenumber k (1/m): least squares of const + trend + cos + sin on
    the wear and on the surface the wheel ran on, along the fully worn zone."""
    x = ds["x"].values
    m = np.column_stack([np.ones_like(x), x - x.mean(), np.cos(k * x), np.sin(k * x)])
    out = []
    for v in ("wear_along_rail", "roughness_along_rail"):
        y = ds[v].isel(seed=0, passage=0, wheel=wheel - 1).values
        c = np.linalg.lstsq(m, y, rcond=None)[0]
        out.append(c[2] - 1j * c[3])
    return complex(out[0] / out[1])


def run(sc: railcorr.Scenario, k: float, amp: float, out: Path, tag: str) -> xr.Dataset:
    nc = out / f"single_{tag}.nc"
    if nc.exists():
        return xr.load_dataset(nc, engine="h5netcdf")
    d = sc.to_dict()["curve"]
    length = d["tangent_length"] + d["transition_length"] + d["circular_length"] + 10.0
    s = np.arange(0.0, length, 2 * np.pi / k / 32)
    f = out / f"cosine_{tag}.txt"
    np.savetxt(f, np.column_stack([s, amp * np.cos(k * s)]), header="distance m, depth m")
    rough = {"kind": "file", "file_high": str(f), "file_low": str(f)}
    ds = railcorr.growth(sc.replace(roughness=rough, corrugation={"kind": "none"}))
    write_netcdf(ds, nc)
    return ds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", type=Path)
    ap.add_argument("--wavelength", type=float, default=0.030, help="m (default 0.030)")
    ap.add_argument("--centre", action="store_true", help="also run the wavelength itself")
    ap.add_argument("--spectrum", type=Path, help="growth.nc of railcorr growth to compare with")
    ap.add_argument("--scenario", default="jin2006-growth")
    a = ap.parse_args()
    sc = railcorr.load_scenario(a.scenario)
    d = sc.to_dict()
    a.out.mkdir(parents=True, exist_ok=True)
    kc = 2 * np.pi / a.wavelength
    dk = np.pi / (4.0 * d["vehicle"]["half_wheelbase"])
    amp = amplitude(d, a.wavelength)
    ks = {"minus": kc - dk, "plus": kc + dk} | ({"centre": kc} if a.centre else {})
    runs = {t: run(sc, k, amp, a.out, f"{t}_{a.wavelength * 1e3:.2f}mm") for t, k in ks.items()}
    print(
        f"{sc.to_dict().get('name', a.scenario)}: cosine of {a.wavelength * 1e3:.2f} mm, "
        f"amplitude {amp * 1e6:.3f} um, at k -+ pi/(2 l_b) = {kc:.3f} -+ {dk:.4f} 1/m"
    )
    spec = xr.load_dataset(a.spectrum, engine="h5netcdf") if a.spectrum else None
    for w in (1, 2, 3, 4):
        j = int(np.argmin(np.abs(np.log(runs["minus"]["band"].values / a.wavelength))))
        sel = {"seed": 0, "passage": 0, "band": j, "wheel": w - 1}
        g = {t: float(r["growth"].isel(**sel)) for t, r in runs.items()}
        h = {t: gain(r, w, ks[t]) for t, r in runs.items()}
        mean = (g["minus"] + g["plus"]) / 2
        big_a = (h["minus"] + h["plus"]) / 2
        sign = 1 if w <= 2 else -1  # leading wheels: the other wheelset is behind, e^(-ik l_b)
        b = sign * (h["minus"] - h["plus"]) / 2j
        line = (
            f"wheel {w}: growth k-d {g['minus']:+.3e}, k+d {g['plus']:+.3e}, mean {mean:+.3e} | "
            f"A {big_a:.3e}, B' {b:.3e}"
        )
        if "centre" in runs:
            p, m = big_a + b, h["centre"]
            line += (
                f" | centre growth {g['centre']:+.3e}, H {m:.3e}, predicted A + B' {p:.3e} "
                f"(|diff| / |B'| {abs(p - m) / abs(b):.2f})"
            )
        if spec is not None:
            js = int(np.argmin(np.abs(np.log(spec["band"].values / a.wavelength))))
            sel = {"passage": 0, "band": js, "wheel": w - 1}
            sm = float(spec["growth_mean"].isel(**sel))
            se = float(spec["growth_std"].isel(**sel)) / math.sqrt(spec.sizes["seed"])
            line += (
                f" | band {spec['band'].values[js] * 1e3:.1f} mm {sm:+.3e} +- {se:.2e} "
                f"(s.e.), (mean - band) / s.e. {(mean - sm) / se:+.1f}"
            )
        print(line)


if __name__ == "__main__":
    main()

"""The growth-rate spectrum (railcorr.growth; docs/model.md "Growth-rate spectrum").

Closed forms first (no engine): the band estimator recovers a known gain and shift; the bands'
resolvability follows the stated rules; the +R / -R irregularity files hold the irregularity
exactly; a measured file excites the bands it has content in. Then the real engine on a small
study (a 0.25 m wear zone 10 m into the circular curve, 20 modes per direction, a 0.6 mm contact
grid; 1.2 mm for the command's test): the roughness-driven wear (W(+R) - W(-R)) / 2 is linear in
the roughness, and a single wavelength on one rail, its wheelbase term averaged out, grows at the
rate the broadband spectrum gives its band."""

from pathlib import Path

import numpy as np
import pytest
import railcorr
import xarray as xr
from conftest import stand_in_for
from railcorr.errors import RailcorrError
from railcorr.growth import (
    MIN_WAVELENGTHS,
    _excited,
    band_table,
    cross_spectra,
    file_band_rms,
    growth,
    initial_depth,
    signed_irregularity,
    third_octave_bands,
)

# ---------------------------------------------------------------- closed forms


def test_the_band_estimator_recovers_a_known_gain_and_shift():
    # R: one cosine at a band centre plus other bands' content; W = g R(x - s) in that band
    # only: growth = g cos(k s) (in-phase part), shift = s. Hann window, 400 samples of 0.8 mm
    # (20 wavelengths of 16 mm): leakage between bands below 1e-3 of the gain.
    dx, n = 0.8e-3, 400
    x = np.arange(n) * dx
    lam, g, s = 10**-1.8, 3e-8, 2.0e-3  # 15.85 mm band, shift 2 mm forward
    k = 2 * np.pi / lam
    other = 0.7 * np.cos(2 * np.pi * x / 0.08 + 0.3)  # an 80 mm wave, another band
    r = np.cos(k * x) + other
    w = g * np.cos(k * (x - s))
    b = third_octave_bands(0.01, 0.04)
    c, rr, _ = cross_spectra(w, r, dx, b[:, 1], b[:, 2])
    j = int(np.argmin(np.abs(b[:, 0] - lam)))
    np.testing.assert_allclose(c[j].real / rr[j], g * np.cos(k * s), rtol=1e-3)
    shift = -np.angle(c[j]) / (2 * np.pi) * lam
    assert abs(shift - s) < 1e-3 * lam


def test_bands_are_resolvable_only_within_the_zone_grid_and_roughness():
    bt = band_table((0.01, 1.0), zone=0.5, dx=1.0e-3, excited=lambda lo, hi: lo > 0.011)
    c = bt["centre"]
    assert c.size == 21 and abs(c[0] - 0.01) < 1e-12 and abs(c[-1] - 1.0) < 1e-12
    ok = bt["resolvable"]
    # long side: 0.5 m / 8.68 = 57.6 mm -> bands up to 50 mm; short side: lower edge >= 4 mm
    assert np.all(
        ok == ((c * MIN_WAVELENGTHS <= 0.5) & (c / 10**0.05 >= 4e-3) & (c / 10**0.05 > 0.011))
    )
    assert "no initial roughness" in bt["why"][0]
    assert "zone shorter" in bt["why"][-1]


def test_the_signed_irregularity_files_hold_plus_and_minus_the_irregularity(tmp_path):
    # The antisymmetric method's +R / -R runs read the irregularity (here a roughness spectrum
    # and a cosine corrugation) from measured-roughness files: at the files' points the depths are
    # +-initial_depth exactly (the engine interpolates them linearly, as initial_depth reads
    # them back); the shortest wavelength has 32 points.
    sc = railcorr.load_scenario("jin2006").replace(
        roughness={"kind": "spectrum", "wavelength_min": 0.01, "wavelength_max": 0.1, "seed": 4},
        corrugation={"kind": "cosine", "depth": 3e-6, "wavelength": 0.04},
    )
    plus, minus = signed_irregularity(sc, tmp_path, (5.0, 12.0))
    d, dp, dm = sc.to_dict(), plus.to_dict(), minus.to_dict()
    assert dp["corrugation"]["kind"] == "none" and dp["roughness"]["kind"] == "file"
    s = np.loadtxt(dp["roughness"]["file_high"])[:, 0]
    assert s[0] == 5.0 and s[-1] == 12.0 and np.max(np.diff(s)) <= 0.01 / 32 * (1 + 1e-9)
    for rail in (0, 1):
        r = initial_depth(d, rail, s, np.zeros(1))[:, 0]
        assert np.abs(r).max() > 1e-6
        np.testing.assert_array_equal(initial_depth(dp, rail, s, np.zeros(1))[:, 0], r)
        np.testing.assert_array_equal(initial_depth(dm, rail, s, np.zeros(1))[:, 0], -r)
    with pytest.raises(RailcorrError, match="cosine2d"):
        signed_irregularity(
            sc.replace(corrugation={"kind": "cosine2d", "lateral_wavelength": 0.02}),
            tmp_path,
            (5.0, 12.0),
        )


def _cosine_file(path, wavelength, amplitude, reach=(80.0, 115.0)):
    """A measured roughness file (distance m, depth m) of one cosine of amplitude `amplitude`
    (m), 32 points a wavelength."""
    s = np.arange(reach[0], reach[1], wavelength / 32)
    np.savetxt(path, np.column_stack([s, amplitude * np.cos(2 * np.pi * s / wavelength)]))
    return str(path)


def test_a_measured_file_excites_only_the_bands_it_has_content_in(tmp_path):
    # One cosine of 25.1 mm (a band centre), amplitude 1 um, over 35 m, on the low rail only: its
    # band rms is a / sqrt(2) (Parseval; the Hann estimate over 1400 wavelengths to ~1e-3), the
    # file excites that band and no other (the leakage of the window and the interpolation's
    # images lie below FILE_FLOOR); two files: the union of their bands.
    lam = 10**-1.6
    low = _cosine_file(tmp_path / "low.txt", lam, 1e-6)
    g = file_band_rms(low)
    assert abs(g(lam / 10**0.05, lam * 10**0.05) / (1e-6 / np.sqrt(2)) - 1) < 1e-2
    assert abs(g.peak / (1e-6 / np.sqrt(2)) - 1) < 1e-2
    sc = {"corrugation": {"kind": "none"}, "roughness": {"kind": "file", "file_low": low}}
    sc["roughness"]["file_high"] = ""
    bt = band_table((0.01, 1.0), zone=10.0, dx=1e-3, excited=_excited(sc))
    assert np.array_equal(np.flatnonzero(bt["resolvable"]), [4])  # the 25.1 mm band
    sc["roughness"]["file_high"] = _cosine_file(tmp_path / "high.txt", 10**-1.8, 1e-6)
    bt = band_table((0.01, 1.0), zone=10.0, dx=1e-3, excited=_excited(sc))
    assert np.array_equal(np.flatnonzero(bt["resolvable"]), [2, 4])  # + the 15.8 mm band


# ---------------------------------------------------------------- the engine

RANGE = {"start": 98.5, "end": 101.8}
"""Bogie from 98.5 m to 101.8 m (started in steady curving): both wheelsets cross the 0.25 m wear
zone at 100-100.25 m, 10 m into the circular curve (R 300 m). There the leading wheels slide
(slip area = contact area, wheel 1 on tread and flange), the trailing ones partly stick: the wear is
the slip's. (0.5 m into the transition, where the previous small study was, creepages are ~1e-5,
the contact sticks but for a sliver at the trailing edge thinner than an element, and the wear
there -- 1e-13 m, a thousandth of the curve's -- is the grid's: docs/model.md.)"""

LAMBDA = 10**-1.6
"""The single wavelength of the low rail (m): the 25.1 mm band centre, 10 wavelengths in the
worn zone."""

LAMBDA_HIGH = 10**-1.8
"""The single wavelength of the high rail (m): the 15.8 mm band centre, another band, so that one
pair of runs checks every wheel and shows each rail's response to the other rail's cosine."""

FINE = {"grid_nx": 31, "grid_ny": 59, "grid_dx": 0.6e-3, "grid_dy": 0.6e-3}
"""The contact grid of the engine's checks (0.6 mm): on the 1.2 mm grid the trailing, partly
sticking wheels' stick/slip boundary moves by whole elements (measured: wheel 4 deviates
16.5 % from linearity there), and the spectrum's band for wheel 4 lies 26 % beyond the single
wavelength's, 4 standard errors of 8 seeds (the broadband roughness, larger, moves the boundary
more): on 0.6 mm the two agree to 2 % (docs/validation.md "Growth-rate spectrum")."""


EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "growth" / "short_zone.toml"
"""The small study (examples/growth/short_zone.toml, also benchmarks/bench_sweep.py's): jin2006
with 20 modes per direction, a 0.25 m wear zone at 100 m, a 15 x 29 contact grid of 1.2 mm, a
roughness spectrum of 10-100 mm (seed 1), a coarse receptance."""


def small(**kw):
    """The small study with the sections of `kw` updated key by key."""
    return railcorr.load_scenario(EXAMPLE).replace(**kw)


HALF = -20 * np.log10(2.0)
"""roughness.level_reference (dB) of half the amplitude: the same wavenumbers and phases."""


def band_amplitude(wavelength):
    """Amplitude (m) of a cosine with the rms of small()'s roughness spectrum in the band of
    `wavelength`: sqrt(2) 1 um 10^(L/20), L = 0 dB + 10 dB/decade log10(lambda / 40 mm)."""
    return np.sqrt(2.0) * 1e-6 * 10 ** (10.0 * np.log10(wavelength / 0.04) / 20.0)


SEEDS = list(range(1, 9))
"""The spectrum's seeds for the single-wavelength check: eight. On the 0.25 m zone the Hann
window's main lobe (+-50 rad/m) is as wide as a band (58 rad/m at 25.1 mm), so one seed's band
value scatters widely (wheel 2 at 25.1 mm: 2.6e-5 a passage from seed to seed, docs/validation.md);
three seeds (the first version of this check) happened to agree with each other to 0.6e-5 and so
understated the spread."""


def wheelbase_step(sc):
    """The wavenumber offset pi / (2 l_b) (1/m), l_b = 2 l_t the bogie's wheelbase: a cosine at k
    also runs under the other wheelset a wheelbase later, so a wheel's single-wavelength gain is
    H(k) = A(k) + B(k) e^(-+i k l_b) (A: its own wheelset's response; B: the other wheelset's,
    through the rail and the bogie) and changes on the scale 2 pi / l_b = 2.6 rad/m, a 1 %
    change of wavelength at 25 mm. The runs at k -+ pi / (2 l_b) have e^(-+i k l_b) in
    quadrature: their mean is A(k), the gain a band of the broadband spectrum averages (its
    cosines' wavenumbers spread over the band, ~50 rad/m, so the e^(-+i k l_b) term averages
    out over seeds)."""
    return np.pi / (4.0 * float(sc.to_dict()["vehicle"]["half_wheelbase"]))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """railcorr.growth (antisymmetric: +R and -R per seed) of SEEDS and of one cosine on each rail
    (measured-roughness files, near LAMBDA_HIGH on the high rail and LAMBDA on the low one, each of
    its band's rms in the spectrum) at the two wavenumbers k -+ wheelbase_step: 20 passages on the
    0.6 mm grid FINE."""
    d = tmp_path_factory.mktemp("single")
    dk = wheelbase_step(small())
    single = {}
    for sign, name in ((-1, "minus"), (1, "plus")):
        lh, ll = (2 * np.pi / (2 * np.pi / lam + sign * dk) for lam in (LAMBDA_HIGH, LAMBDA))
        files = {
            "kind": "file",
            "file_high": _cosine_file(d / f"high_{name}.txt", lh, band_amplitude(LAMBDA_HIGH)),
            "file_low": _cosine_file(d / f"low_{name}.txt", ll, band_amplitude(LAMBDA)),
        }
        single[name] = growth(small(contact=FINE, roughness=files), **RANGE)
    return {"spectrum": growth(small(contact=FINE), seeds=SEEDS, **RANGE), "single": single}


@pytest.fixture(scope="module")
def linear(runs):
    """railcorr.growth of seed 1 at full (the spectrum's first seed) and half the amplitude on the
    0.6 mm grid: 2 passages more."""
    return {
        "full": runs["spectrum"],
        "half": growth(
            small(contact=FINE, roughness={"level_reference": HALF}), seeds=[1], **RANGE
        ),
    }


def _along(ds, v, seed=0):
    a = ds[v].isel(seed=seed, passage=0).values
    return a - a.mean(-1, keepdims=True)


LINEARITY = 0.05
"""Tolerance of the linearity check (rms relative): the odd-order terms left in W_lin are O(R^2)
relative; the dynamics' inputs (loads, creepages) show them below 0.5 % at this roughness,
shrinking x4 per halving (measured); the rest is the contact grid's element discreteness,
which converges with the grid (W_lin full vs half, wheels 1-4: 1.8/0.9/4.4/16.5 % on 1.2 mm,
0.7/1.1/2.4/4.6 % on 0.6 mm, measured before the contact code's speed-up)."""


@pytest.mark.slow
def test_halving_the_roughness_halves_the_undulatory_wear_it_causes(linear):
    # Linearity of W_lin = (W(+R) - W(-R)) / 2 along the rail (seed 1 at full and half the
    # amplitude: level - 6.02 dB, the same phases and wavenumbers; the 0.6 mm grid FINE): the
    # even-order terms cancel, the odd ones are O(R^2) relative. Tolerance LINEARITY.
    full, half = linear["full"], linear["half"]
    # the fully worn part of the zone (where every wheel's patch passed whole) may differ by an
    # element between the runs: compare on the common points
    xs = np.intersect1d(full["x"].values, half["x"].values)
    assert xs.size >= full.sizes["x"] - 2
    full, half = full.sel(x=xs), half.sel(x=xs)
    for v in ("wear_along_rail", "rail_wear_along_rail"):
        a, b = _along(full, v), _along(half, v)
        err = np.sqrt(((a - 2 * b) ** 2).mean(-1) / (a**2).mean(-1))
        print(v, "relative deviation from linearity", err)
        assert np.all(err < LINEARITY), (v, err)
    # the roughness itself halves exactly (the synthesis; rail 1 under wheel 1)
    ra = full["roughness_along_rail"].isel(seed=0, passage=0, wheel=0).values
    rb = half["roughness_along_rail"].isel(seed=0, passage=0, wheel=0).values
    np.testing.assert_allclose(ra, 2 * rb, rtol=1e-12, atol=1e-18)
    # and so the growth rates are the same (each run's own spectrum)
    full, half = linear["full"], linear["half"]
    ok = full["resolvable"].values.astype(bool)
    g1 = full["growth"].isel(seed=0, passage=0).values[..., ok]
    g2 = half["growth"].isel(seed=0, passage=0).values[..., ok]
    print("growth full", g1, "half", g2)
    np.testing.assert_allclose(g2, g1, atol=LINEARITY * np.abs(g1).max())


def _transfer(ds, wheel_from, wheel_to, j):
    """Re(sum W_to R_from*) / sum |R_from|^2 in band j: the wear of one wheel per unit of the
    surface another wheel ran on (the cross-rail response)."""
    w = ds["wear_along_rail"].isel(seed=0, passage=0, wheel=wheel_to - 1).values
    r = ds["roughness_along_rail"].isel(seed=0, passage=0, wheel=wheel_from - 1).values
    lo, hi = ds["band_lower"].values[j : j + 1], ds["band_upper"].values[j : j + 1]
    c, rr, _ = cross_spectra(w, r, float(ds.attrs["dx"]), lo, hi)
    return float(c[0].real / rr[0])


@pytest.mark.slow
def test_a_single_wavelength_grows_at_the_rate_of_its_band_in_the_spectrum(runs):
    # One cosine on each rail (near LAMBDA_HIGH on the high rail, wheels 1 and 3; near LAMBDA on
    # the low one, wheels 2 and 4), at k -+ pi / (2 l_b) (wheelbase_step): the mean of the two
    # runs' growth rates, A(k) (the single-wavelength gain with the other wheelset's
    # contribution, in quadrature between the two, averaged out), is the rate the broadband
    # spectrum (SEEDS, the rails independent) gives its rail's band, within the spread of the
    # seeds: |g_single - mean| <= 3 standard deviations of the mean. Source of the spread: the
    # band's cosines lie at random wavenumbers over its width, where the response is not
    # constant, and are not resolved on the 0.25 m zone; the other rail's roughness adds its
    # uncorrelated response; the finite zone leaks neighbouring bands in. The spectrum's rails
    # are independent, so its expected growth is the response to the wheel's own rail only: the
    # cosine must lie on one rail (the cross-rail response, printed below, is <= 3 % of the own).
    # A single cosine at the band centre alone gives A + B e^(-+i k l_b) instead: for wheel 2
    # (|B| / |A| = 0.8 here) +2.31e-5 against the band's -0.6e-5 (docs/validation.md).
    spec, pair = runs["spectrum"], runs["single"]
    band = spec["band"].values
    jh, jl = (int(np.argmin(np.abs(band - lam))) for lam in (LAMBDA_HIGH, LAMBDA))
    for one in pair.values():
        assert np.array_equal(np.flatnonzero(one["resolvable"].values), [jh, jl])
    assert spec["resolvable"].values[jh] and spec["resolvable"].values[jl]
    n = spec.sizes["seed"]
    assert n == len(SEEDS)
    cases = [("wheel", w, j) for w, j in ((1, jh), (2, jl), (3, jh), (4, jl))]
    cases += [("rail", 1, jh), ("rail", 2, jl)]
    bad = []
    for who, i, j in cases:
        sfx = "" if who == "wheel" else "_rail"
        sel = {"passage": 0, "band": j, who: i - 1}
        gm, gp = (float(one[f"growth{sfx}"].isel(seed=0, **sel)) for one in pair.values())
        g1 = (gm + gp) / 2
        m = float(spec[f"growth{sfx}_mean"].isel(**sel))
        sd = float(spec[f"growth{sfx}_std"].isel(**sel))
        g = spec[f"growth{sfx}"].isel(**sel).values
        ok = abs(g1 - m) <= 3 * sd / np.sqrt(n) + 1e-3 * abs(m)
        print(
            who,
            i,
            f"band {band[j] * 1e3:.1f} mm single {g1:.3e} (k - dk {gm:.3e}, k + dk {gp:.3e})",
            f"spectrum {m:.3e} +- {sd:.2e} (std of {n} seeds)",
            "per seed",
            g,
            "ok" if ok else "FAILS",
        )
        if not ok:
            bad.append((who, i, g1, m, sd))
    # the other rail's response (printed, docs/validation.md): each rail's wheels' wear in the
    # other rail's band per unit of the other rail's cosine
    one = pair["minus"]
    for src, dst, j in ((2, 1, jl), (2, 3, jl), (1, 2, jh), (1, 4, jh)):
        print(
            f"wheel {dst} per unit of wheel {src}'s surface, band {band[j] * 1e3:.1f} mm:",
            f"{_transfer(one, src, dst, j):.3e}",
            f"(own: {_transfer(one, src, src, j):.3e})",
        )
    assert not bad, bad


@pytest.mark.slow
def test_the_growth_file_is_drawn_and_reported(runs, tmp_path):
    from railcorr import plots
    from railcorr.commands.plot import plot_command
    from railcorr.report import write_report
    from railcorr.results import write_netcdf
    from rich.console import Console

    ds = runs["spectrum"]
    assert ds.attrs["kind"] == "growth" and ds.attrs["method"] == "antisymmetric"
    p = write_netcdf(ds, tmp_path / "growth.nc")
    paths = plot_command(p, tmp_path, Console(file=open(tmp_path / "log", "w")))  # noqa: SIM115
    names = {q.stem for q in paths}
    assert {"growth_wavelength", "growth_frequency", "growth_phase"} <= names
    assert all(q.stat().st_size > 10_000 for q in paths)
    html = write_report(ds, tmp_path / "report.html", "railcorr growth", figures=plots.figures(ds))
    text = html.read_text()
    assert "growth rate per wheel, in 1e-" in text and "per passage" in text
    assert "not resolvable" in text


SMALL_TOML = EXAMPLE.read_text()
"""small() as a scenario file (its coarse receptance: the coupled resonances' path)."""


def _cli(*args):
    import subprocess
    import sys

    return subprocess.run(
        [sys.executable, "-m", "railcorr.cli", *args], capture_output=True, text=True
    )


@pytest.mark.slow
def test_the_growth_command_writes_the_spectrum_report_and_redraws(tmp_path):
    # `railcorr growth` end to end on small() (one seed, +R and -R: 2 passages, the receptance
    # for the marks): growth.nc of kind "growth", the report, and `railcorr plot` redraws it.
    scen = tmp_path / "small.toml"
    scen.write_text(SMALL_TOML)
    out = tmp_path / "out"
    r = _cli(
        "growth",
        str(scen),
        "-o",
        str(out),
        "--seed",
        "1",
        "--band-max",
        "0.1",
        "--start",
        "98.5",
        "--end",
        "101.8",
    )
    assert r.returncode == 0, r.stderr
    assert "Growth-rate spectrum" in r.stdout
    ds = xr.open_dataset(out / "growth.nc", engine="h5netcdf")
    assert ds.attrs["kind"] == "growth" and ds.attrs["method"] == "antisymmetric"
    assert list(ds["seed"].values) == [1] and ds.sizes["band"] == 11
    assert ds["resolvable"].values.sum() == 5  # 10 - 25 mm in the 0.2532 m worn zone
    assert np.size(ds.attrs["coupled_resonances_hz"]) >= 1
    assert (out / "report.html").stat().st_size > 20_000
    p = _cli("plot", str(out / "growth.nc"), "-o", str(tmp_path / "again"))
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "again" / "growth_wavelength.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        (
            '[corrugation]\nkind = "none"',
            '[dent]\nkind = "vertical"\n[corrugation]\nkind = "none"',
            'dent.kind = "vertical"',
        ),
        ("zone_length = 0.25", "zone_length = 0.05", "wear.zone_length = 0.05 m"),
    ],
)
def test_the_growth_command_refuses_bad_input_in_one_line(tmp_path, old, new, message):
    # before any passage: exit 2, one line naming the key and value, no traceback
    scen = tmp_path / "bad.toml"
    assert old in SMALL_TOML
    scen.write_text(SMALL_TOML.replace(old, new))
    r = _cli("growth", str(scen), "-o", str(tmp_path / "out"))
    assert r.returncode == 2
    lines = [ln for ln in (r.stderr + r.stdout).splitlines() if ln.strip()]
    assert len(lines) == 1 and message in lines[0], lines
    assert "Traceback" not in r.stderr


@pytest.mark.slow
def test_runs_side_by_side_give_bitwise_the_runs_one_after_another():
    # growth(workers=2) runs +R and -R at once (threads: the engine releases the GIL; each run
    # its own engine, the contact table built once and shared): every variable bitwise that of
    # workers=1. A bad count is refused before any run.
    a = growth(small(), seeds=[1], workers=1, **RANGE)
    b = growth(small(), seeds=[1], workers=2, **RANGE)
    assert set(a.variables) == set(b.variables)
    for v in a.variables:
        assert np.asarray(a[v]).tobytes() == np.asarray(b[v]).tobytes(), v
    with pytest.raises(RailcorrError, match="workers = 0"):
        growth(small(), seeds=[1], workers=0, **RANGE)


@pytest.mark.slow
def test_ctrl_c_stops_the_runs_side_by_side_without_a_traceback(tmp_path):
    # `railcorr growth` with its two runs side by side (the default on 2 cores or more), 20
    # passages each (minutes): SIGINT a few seconds in (engines being built or running) stops
    # both at their next progress call, within a minute (measured 0.5-2 s); exit 130, no
    # traceback, no growth.nc.
    import os
    import signal
    import subprocess
    import sys
    import time

    scen = tmp_path / "small.toml"
    scen.write_text(SMALL_TOML)
    out = tmp_path / "out"
    args = [sys.executable, "-m", "railcorr.cli", "growth", str(scen), "-o", str(out)]
    args += ["--seed", "1", "--band-max", "0.1", "--start", "98.5", "--end", "101.8"]
    tmp = tmp_path / "tmp"  # where growth writes its +R / -R files just before the runs start
    tmp.mkdir()
    p = subprocess.Popen(
        [*args, "--no-receptance", "--workers", "2", "--passages", "20"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "TMPDIR": str(tmp)},
        # Python installs its KeyboardInterrupt handler only if SIGINT is not ignored at its
        # start; a suite started in the background (`nohup ... &`) passes SIG_IGN down
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        t0 = time.time()
        while not list(tmp.glob("railcorr-growth-*/seed-1/minus_file_low.txt")):
            assert p.poll() is None, p.communicate()
            assert time.time() - t0 < 120
            time.sleep(0.05)
        time.sleep(2.0)  # the two engines being built or running
        assert p.poll() is None, p.communicate()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=60)
    finally:
        p.kill()
    assert p.returncode == 130, err
    assert "Traceback" not in err
    assert not (out / "growth.nc").exists()


def test_a_failing_run_stops_the_others_and_its_error_is_the_one_said(monkeypatch):
    # runs side by side: when one fails, the others are stopped at their next progress call
    # (not run to their end) and the failure's own error is raised, not a stopped run's
    import importlib
    import time

    gmod = importlib.import_module("railcorr.growth")
    seen = []

    @stand_in_for(gmod.evolve)
    def fake_evolve(s, passages, progress=None, **kw):
        if "minus" in s.to_dict()["roughness"]["file_low"]:
            time.sleep(0.2)
            raise RailcorrError("the -R run failed here")
        t0 = time.time()
        while progress(1, 0.5, 100.0) is not False:  # the +R run: on until told to stop
            time.sleep(0.01)
            if time.time() - t0 > 20.0:  # not told: end (the test fails, it does not hang)
                seen.append("not stopped")
                raise RailcorrError("the +R run was never stopped")
        seen.append("stopped")
        raise RailcorrError("the run was stopped before its first passage was complete")

    monkeypatch.setattr(gmod, "evolve", fake_evolve)
    with pytest.raises(RailcorrError, match="the -R run failed here"):
        growth(small(), seeds=[1], workers=2, **RANGE)
    assert seen == ["stopped"]

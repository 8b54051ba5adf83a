"""The coupled passage: static loads, steady curving, independence of the
moving track window and of the time step, refusal of an unstable step, the results file.

References: the paper (Jin et al., Section 3.1: static wheel load 56 kN, steady curving in the
circle: leading / trailing wheelset lateral shift ~10 / 4.7 mm and yaw ~0.31 / -0.076 deg) and
Table 2 (static wheel load (M_c + M_t + 2 M_w) g / 4 = 55.9 kN).
"""

from __future__ import annotations

import numpy as np
import pytest
import railcorr
from conftest import near_wear_zone
from railcorr.errors import RailcorrError

SMALL_TABLE = (6e-3, 61, 10e-3, 5)


def _scenario(**changes):
    return railcorr.load_scenario("jin2006").replace(**changes)


def test_static_wheel_loads_on_straight_smooth_track():
    # Table 2: (17000 + 3000 + 2 * 1400) kg * 9.81 / 4 = 55.9 kN per wheel. The track starts in
    # static equilibrium under these loads, so the normal loads stay at them (tolerance 0.5 %:
    # the sleeper-passing fluctuation on discrete supports is ~0.5 % peak).
    sc = _scenario(corrugation={"kind": "none"}, curve={"tangent_length": 50.0})
    ds = railcorr.run(sc, start=1.2, end=2.4, table=SMALL_TABLE)
    n = ds["normal_load"]
    assert np.allclose(ds.attrs["static_wheel_loads"], 55.9e3, rtol=0.005)
    mean = n.mean("time").values
    assert np.all(np.abs(mean - 55.9e3) < 0.005 * 55.9e3), mean
    assert float(np.abs(n - 55.9e3).max()) < 0.02 * 55.9e3
    # Centred wheelsets stay centred on straight smooth track.
    assert float(np.abs(ds["wheelset_lateral_shift"]).max()) < 1e-5


def _short_curve():
    # A short alignment: 5 m tangent, 25 m transition, 40 m circle of the paper's radius, cant
    # and speed, so that the steady state in the circle is that of the paper's curve. The lateral
    # curving dynamics is slow (< 10 Hz): 40 modes per direction and a 20 us step resolve it.
    return _scenario(
        corrugation={"kind": "none"},
        curve={"tangent_length": 5.0, "transition_length": 25.0, "circular_length": 40.0},
        track_model={"modes_vertical": 40, "modes_lateral": 40, "modes_torsion": 40},
        numerics={"time_step": 2.0e-5, "output_interval": 2e-3, "output_bandwidth": 150.0},
        wear={"zone_start": 50.0},
    )


@pytest.mark.slow
def test_steady_curving_in_the_circle_beside_the_paper():
    # The time-domain passage through the transition into the circle must settle on the
    # quasi-static curving equilibrium of the same model on the flexible track (found directly,
    # without time stepping: the start state of a run begun in the circle, `start_state`), and
    # show the paper's qualitative picture. The paper's numbers (Section 3.1: leading 10 mm,
    # 0.31 deg; trailing 4.7 mm, -0.076 deg) are printed beside ours: with S1002 / UIC60 in place
    # of its LM / CHN60 and the contact at each patch the leading wheelset runs 19 %
    # further out and yaws 35 % more (docs/validation.md "Passage": what moved them).
    sc = _short_curve()
    ds = railcorr.run(sc, table=(12e-3, 121, 20e-3, 9), wear=False)
    st = railcorr.passage.steady_curving(ds, length=15.0)
    y1, y2 = st["lateral_shift_mm"]
    p1, p2 = st["yaw_deg"]
    print(
        f"\nsteady curving (R = 300 m, 100 mm cant, 80 km/h): lateral shift leading {y1:.2f} mm,"
        f" trailing {y2:.2f} mm (paper ~10, 4.7); yaw leading {p1:.3f} deg, trailing"
        f" {p2:.3f} deg (paper 0.31, -0.076)"
    )
    # Steady: the last 15 m vary little.
    s = ds["wheelset_distance"].sel(wheelset=1)
    m = s >= float(s.max()) - 15.0
    ys = ds["wheelset_lateral_shift"].sel(wheelset=1)[m] * 1e3
    assert float(ys.std()) < 0.5
    # The independent solution: the quasi-static equilibrium at the last position.
    end = float(ds["distance"].max())
    eq = railcorr.run(sc, start=end - 0.5, end=end, table=(12e-3, 121, 20e-3, 9))
    assert eq.attrs["start_state"].startswith("quasi-static equilibrium")
    qy = eq["wheelset_lateral_shift"].isel(time=0).values * 1e3
    qp = np.degrees(eq["wheelset_yaw"].isel(time=0).values)
    print(
        f"quasi-static equilibrium there: leading {qy[0]:.2f} mm, {qp[0]:.3f} deg; trailing "
        f"{qy[1]:.2f} mm, {qp[1]:.3f} deg"
    )
    # Within 3 % (leading) and 0.3 mm / 0.03 deg (trailing, whose yaw is near zero): the time
    # integration is second order and the circle's steady state is reached (the last 15 m).
    assert abs(y1 - qy[0]) < 0.03 * abs(qy[0])
    assert abs(p1 - qp[0]) < 0.03 * abs(qp[0])
    assert abs(y2 - qy[1]) < 0.3
    assert abs(p2 - qp[1]) < 0.03
    # The paper's qualitative picture. Right-hand curve: the leading wheelset runs out towards
    # the high (left, -y) rail, further than the trailing one, with its nose towards the high
    # rail (negative yaw here: +yaw turns the nose right); the trailing wheelset's yaw is much
    # smaller (the paper's -0.076 deg against 0.31).
    assert y1 < 0 and abs(y1) > abs(y2)
    assert p1 < 0 and abs(p2) < 0.3 * abs(p1)
    # Creep-force saturation |F_t| / (f N) in the circle, per patch. The paper (Section 3.1):
    # the leading wheels in full slip, the trailing not. The leading low-rail wheel 2 within 2 %
    # of full slip; the trailing high-rail wheel 3 clearly below (< 0.8). Not asserted, written
    # in docs/validation.md "Passage" as disagreements: the leading high-rail wheel 1, whose
    # tread and flange patches are at 0.90 and 0.78 with Shen-Hedrick-Elkins now that their
    # creepages are taken at their own contact points (1.00 when they were taken at the
    # wheelset's nominal contact point), and the trailing low-rail wheel 4 (0.88).
    sat = railcorr.passage.creep_saturation(ds, length=15.0, patch="tread")
    flange = railcorr.passage.creep_saturation(ds, length=15.0, patch="flange")
    print(
        f"creep-force saturation, tread patches of wheels 1-4: {[round(x, 3) for x in sat]};"
        f" flange of wheel 1: {flange[0]:.3f}"
    )
    assert sat[1] > 0.98
    assert sat[2] < 0.8
    assert all(0.0 <= x <= 1.0 + 1e-9 for x in sat)


def _corrugated_stretch(**extra):
    # Corrugation from s = 0.5 m (a 0.5 m tangent), the vehicle entering it at once.
    changes = {
        "corrugation": {"kind": "cosine", "depth": 0.01e-3},
        "curve": {"tangent_length": 0.5},
    }
    for k, v in extra.items():
        changes.setdefault(k, {}).update(v)
    return _scenario(**changes)


def _wheel1_tail(ds, start):
    s = ds["distance"]
    m = s >= start
    return ds["distance"][m].values, ds["normal_load"].sel(wheel=1)[m].values


def _window(spans):
    modes = 5 * spans  # the same shortest modal wavelength (2 l / modes = 0.24 m) as 20 / 100
    return {"spans": spans, "modes_vertical": modes, "modes_lateral": modes, "modes_torsion": modes}


@pytest.mark.slow
def test_window_length_position_and_time_step_independence():
    # The same 1.2 m stretch of corrugated track (0.01 mm, 30 mm, from s = 0.5 m), compared on
    # the normal load of wheel 1 over its last 0.3 m (0.1 ms samples) against a 40-span window
    # (200 modes per direction), each window moved one span (shift_lead 1) or two spans past its
    # centre. The corrugation makes a ~16 kN peak-to-trough fluctuation. Tolerances (stated in
    # docs/validation.md "Passage"): the paper's 20-span window within 2 % of the static load
    # (the hinged window ends reflect the 741 Hz bending waves back to the wheels), 30 spans
    # within 0.5 %, half the time step within 0.2 %.
    common = {"numerics": {"output_interval": 1e-4}}
    s0, s1 = 1.25, 2.45
    runs = {}
    for spans in (20, 30, 40):
        for lead in (1.0, 2.0):
            if spans == 40 and lead == 2.0:
                continue
            sc = _corrugated_stretch(track_model=_window(spans), **common)
            runs[(spans, lead)] = railcorr.run(
                sc, start=s0, end=s1, shift_lead=lead, table=SMALL_TABLE
            )
    runs["dt/2"] = railcorr.run(
        _corrugated_stretch(numerics={"time_step": 2e-6, "output_interval": 1e-4}),
        start=s0,
        end=s1,
        table=SMALL_TABLE,
    )
    assert runs[(20, 1.0)].attrs["window_shifts"] >= 1
    _, ref = _wheel1_tail(runs[(40, 1.0)], s1 - 0.3)
    fluct = float(ref.max() - ref.min())
    assert fluct > 5e3  # the corrugation does excite the contact

    def diff(a, b):
        m = min(len(a), len(b))
        return float(np.abs(a[:m] - b[:m]).max())

    static = 55.9e3
    for key, tol in (((20, 1.0), 0.02), ((20, 2.0), 0.02), ((30, 1.0), 0.005), ((30, 2.0), 0.005)):
        _, n = _wheel1_tail(runs[key], s1 - 0.3)
        d = diff(n, ref)
        print(
            f"\nwindow {key[0]} spans, moved {key[1]:.0f} span(s) past the centre: "
            f"max |dN| = {d:.0f} N = {100 * d / static:.2f} % of the static load "
            f"({100 * d / fluct:.1f} % of the fluctuation)"
        )
        assert d < tol * static, (key, d)
    _, n20 = _wheel1_tail(runs[(20, 1.0)], s1 - 0.3)
    _, nh = _wheel1_tail(runs["dt/2"], s1 - 0.3)
    d = diff(nh, n20)
    print(
        f"time step 2 us vs 4 us: max |dN| = {d:.0f} N = "
        f"{100 * d / static:.2f} % of the static load"
    )
    assert d < 0.002 * static


def test_too_large_time_step_is_refused_with_one_line():
    sc = _scenario(numerics={"time_step": 2e-5})
    with pytest.raises(RailcorrError) as e:
        railcorr.run(sc, start=1.2, end=1.3, table=SMALL_TABLE)
    msg = str(e.value)
    assert msg.startswith("numerics.time_step = 2e-5 s: too large") and "\n" not in msg
    assert "time_step <=" in msg


def test_results_file_has_the_design_variables(tmp_path):
    sc = _scenario(curve={"tangent_length": 0.5})
    ds = railcorr.run(sc, start=1.2, end=1.5, table=SMALL_TABLE)
    for v in (
        "normal_load",
        "creepage_longitudinal",
        "creepage_lateral",
        "creepage_spin",
        "tangential_force_longitudinal",
        "tangential_force_lateral",
        "acc_rail_vertical",
        "acc_rail_lateral",
    ):
        assert ds[v].dims == ("time", "wheel") and "units" in ds[v].attrs
    for v in (
        "wheelset_lateral_shift",
        "wheelset_yaw",
        "acc_wheelset_vertical",
        "acc_wheelset_lateral",
    ):
        assert ds[v].dims == ("time", "wheelset")
    assert "acc_sleeper_vertical" in ds and "acc_ballast_vertical" in ds
    assert list(ds["wheel"].values) == [1, 2, 3, 4]
    assert ds.attrs["profile_note"] == railcorr.results.profile_note(sc)
    p = railcorr.results.write_netcdf(ds, tmp_path / "results.nc")
    back = railcorr.results.open_results(p)
    assert np.allclose(back["normal_load"].values, ds["normal_load"].values)


def test_progress_callback_is_called_and_can_stop_the_run():
    calls = []

    def cb(frac, s):
        calls.append((frac, s))
        return len(calls) < 2

    sc = _scenario(curve={"tangent_length": 50.0}, corrugation={"kind": "none"})
    ds = railcorr.run(sc, start=1.2, end=2.4, table=SMALL_TABLE, progress=cb, progress_every=2000)
    assert len(calls) == 2 and 0 < calls[0][0] < calls[1][0] < 1
    assert ds.attrs["interrupted"] == 1
    assert float(ds["distance"].max()) < 2.4


@pytest.mark.slow
def test_wheelset_acceleration_falls_with_the_corrugation_wavelength():
    # Paper, Section 3.1: at 0.01 mm depth "the wheelset acceleration at 200 mm wavelength is
    # about 1/10 of that at 30 mm". Short runs (1.4 m) on a 0.5 m tangent then the corrugation,
    # the leading wheelset's vertical acceleration at the passing frequency v / lambda over
    # 1.2 m (from 2 m into the corrugation). Monotone fall 30 > 80 > 200 mm, and the 200 / 30 mm
    # ratio between 1/20 and 1/5 (measured 0.11; in the circle, docs/validation.md "Passage",
    # 0.11 as well).
    acc = []
    for lam in (0.03, 0.08, 0.2):
        sc = _corrugated_stretch(
            corrugation={"wavelength": lam},
            wear={"zone_start": 2.05, "zone_length": 1.2},
            numerics={"output_interval": 1e-4, "output_interval_wear_zone": 1e-4},
        )
        ds = railcorr.run(sc, start=1.25, end=2.65, table=SMALL_TABLE)
        acc.append(railcorr.passage.acceleration_table(ds)["vertical"][0])
    print(f"\nwheelset vertical acceleration (g) at 30 / 80 / 200 mm: {acc}")
    assert acc[0] > acc[1] > acc[2] > 0
    assert 1 / 20 < acc[2] / acc[0] < 1 / 5


def test_missing_roughness_file_names_the_key_and_path(tmp_path):
    missing = tmp_path / "nope.txt"
    sc = _scenario(roughness={"kind": "file", "file_high": str(missing)})
    with pytest.raises(RailcorrError) as e:
        railcorr.run(sc, start=1.2, end=1.3, table=SMALL_TABLE)
    msg = str(e.value)
    assert "roughness.file_high" in msg and "nope.txt" in msg and "\n" not in msg


def test_measured_roughness_file_of_a_cosine_gives_the_cosine_corrugation(tmp_path):
    # A file holding Eq. 29 itself (0.01 mm, 30 mm, from s = 0.5 m, 0.25 mm samples) on both
    # rails must give the passage of the cosine corrugation: wheel 1 normal load over the last
    # 0.3 m of a 1.2 m run within 0.5 % of the 16 kN fluctuation (the linear interpolation's
    # error at 0.25 mm is (k h)^2 / 8 = 0.3 % of the depth; its slope is piecewise constant).
    s = np.arange(0.0, 5.0, 0.25e-3)
    w = np.where(s >= 0.5, 0.5e-5 * (1.0 - np.cos(2 * np.pi * (s - 0.5) / 0.03)), 0.0)
    p = tmp_path / "rail.txt"
    np.savetxt(p, np.column_stack([s, w]), header="distance m, depth m")
    common = {"numerics": {"output_interval": 1e-4}}
    ref = railcorr.run(_corrugated_stretch(**common), start=1.25, end=2.45, table=SMALL_TABLE)
    sc = _corrugated_stretch(
        corrugation={"kind": "none"},
        roughness={"kind": "file", "file_high": str(p), "file_low": str(p)},
        **common,
    )
    ds = railcorr.run(sc, start=1.25, end=2.45, table=SMALL_TABLE)
    _, a = _wheel1_tail(ref, 2.15)
    _, b = _wheel1_tail(ds, 2.15)
    diff = float(np.abs(a - b).max())
    fluct = float(a.max() - a.min())
    print(f"\nfile vs Eq. 29: max difference {diff:.0f} N of a {fluct / 1e3:.1f} kN fluctuation")
    assert fluct > 10e3
    assert diff < 0.005 * fluct


def test_histories_do_not_alias_outside_the_wear_zone():
    # Outside the wear zone the histories were once sampled every 1 ms without a
    # filter: the 741 Hz response to the 30 mm corrugation (v / lambda at 80 km/h) appeared at
    # 1000 - 741 = 259 Hz. Now every history is low-pass filtered (flat to 2 kHz) and sampled
    # every 0.2 ms: the spectrum over a stretch outside the wear zone peaks at v / lambda.
    sc = _corrugated_stretch()
    ds = railcorr.run(sc, start=1.25, end=2.45, table=SMALL_TABLE)
    assert not bool(railcorr.passage.wear_zone_mask(ds, 1).any())
    t = ds["time"].values
    dt = float(np.median(np.diff(t)))
    assert abs(dt - 2e-4) < 1e-9
    assert "low-pass filtered" in ds.attrs["sampling"]
    x = ds["normal_load"].sel(wheel=1).values
    m = ds["distance"].values > 1.55  # after the corrugation's start transient
    x = x[m] - x[m].mean()
    w = np.hanning(x.size)
    amp = np.abs(np.fft.rfft(x * w))
    f = np.fft.rfftfreq(x.size, dt)
    band = (f > 100) & (f < 2400)
    peak = float(f[band][np.argmax(amp[band])])
    f0 = sc["operation"]["speed"] / sc["corrugation"]["wavelength"]
    print(f"\nnormal-load spectrum outside the wear zone: peak {peak:.0f} Hz (v / lambda {f0:.0f})")
    assert abs(peak - f0) <= 1.5 * (f[1] - f[0])


def _hash_of_a_run(threads: int) -> str:
    import os
    import subprocess
    import sys

    code = (
        "import hashlib, numpy as np, railcorr\n"
        "sc = railcorr.load_scenario('jin2006').replace(curve={'tangent_length': 0.5})\n"
        "ds = railcorr.run(sc, start=1.25, end=1.5, table=(6e-3, 61, 10e-3, 5))\n"
        "h = hashlib.sha256()\n"
        "for k in sorted(ds.data_vars):\n"
        "    h.update(np.ascontiguousarray(ds[k].values).tobytes())\n"
        "print(h.hexdigest())\n"
    )
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return out.stdout.strip()


@pytest.mark.slow
def test_same_numbers_on_any_thread_count():
    # The same run on 1 and 2 threads gives bitwise the same histories (the
    # dense static solve of the start is sequential; parallel work elsewhere is split so that
    # each number is computed whole by one thread).
    assert _hash_of_a_run(1) == _hash_of_a_run(2)


@pytest.mark.slow
def test_a_run_started_in_the_curve_starts_in_steady_curving():
    # A run begun inside the circle used to start from the straight-track state
    # and carry the start transient into its results (at 60 km/h the trailing wheelset's shift
    # over 96-100 m was -1.7 mm where the full passage has -4.4 mm). It now starts from the
    # quasi-static curving equilibrium of the same model: on the short curve at 60 km/h, the
    # trailing (and leading) wheelset's shift over the first 4 m equals the full passage's there
    # within 0.1 mm.
    sc = _short_curve().replace(operation={"speed": 60.0 / 3.6})
    full = railcorr.run(sc, table=(12e-3, 121, 20e-3, 9), wear=False)
    part = railcorr.run(sc, start=60.0, end=64.0, table=(12e-3, 121, 20e-3, 9))
    assert "quasi-static equilibrium" in part.attrs["start_state"]
    m = (full["distance"] >= 60.0) & (full["distance"] <= 64.0)
    for ws in (1, 2):
        a = float(full["wheelset_lateral_shift"].sel(wheelset=ws)[m].mean()) * 1e3
        b = float(part["wheelset_lateral_shift"].sel(wheelset=ws).mean()) * 1e3
        print(f"\nwheelset {ws}: full passage {a:.3f} mm, started at 60 m {b:.3f} mm")
        assert abs(a - b) < 0.1


@pytest.mark.slow
def test_progress_every_is_honoured_in_a_run_with_wear_or_refused_in_one_line():
    # A run with wear goes through the wear engine, which calls back every WEAR_PROGRESS_EVERY
    # time steps: a multiple of it is honoured (every k-th call), any other interval refused.
    from railcorr.evolution import WEAR_PROGRESS_EVERY

    sc = near_wear_zone(wear={"zone_length": 0.1})
    run = {"start": 1.25, "end": 4.0, "table": SMALL_TABLE}
    seen = {}
    for every in (None, 2 * WEAR_PROGRESS_EVERY):
        calls = []
        ds = railcorr.run(
            sc, progress=lambda f, s, c=calls: c.append(f), progress_every=every, **run
        )
        assert ds.attrs["wear"] == 1
        seen[every] = calls
    steps = int(ds.attrs["steps"])
    assert len(seen[None]) == (steps - 1) // WEAR_PROGRESS_EVERY
    assert seen[2 * WEAR_PROGRESS_EVERY] == seen[None][1::2]
    with pytest.raises(RailcorrError, match="progress_every = 3000 time steps") as e:
        railcorr.run(sc, progress=lambda f, s: True, progress_every=3000, **run)
    assert "\n" not in str(e.value)

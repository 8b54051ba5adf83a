"""Contact geometry of the LMA wheel on the CHN60 rail at 1:40 in the paper's layout (gauge
1437 mm, back-to-back 1353 mm, r0 457.5 mm; preset ``jin2006-chn``), and the equivalent
conicity of both profile pairs.

References (no published contact-geometry table for this pair was found, so the checks are
independent computations, as `test_geometry_benchmark.py` does beside CONTACT for S1002/UIC60):

1. an independent construction of both profiles in numpy from the profiles' published arcs (radii,
   centres; each piece ending at its tangent point with the next, the circle formulas written
   here, not the engine's ``geometry/profile_arcs.rs``), on a 5 µm grid, placed by the same
   rules (rail canted 1:40 about its top, gauge point 14 mm below the top, flange back at half the
   back-to-back distance), and a brute-force rigid-contact solver: roll by bisection until both
   wheels' minimum vertical gaps are equal (zero yaw), contact at the minimum gap, refined by a
   parabola through the three lowest samples;
2. for the equivalent conicity, the wavelength of the kinematic oscillation
   y'' = -Δr(y) / (2 e0 r0) integrated with scipy's ``solve_ivp`` on the engine's Δr function,
   and Klingel's tan(gamma_e) = e0 r0 (2 pi / lambda)^2 (EN 15302:2008+A1:2010, Annex B).
"""

import numpy as np
import pytest
import railcorr
from railcorr import geometry, load_scenario
from railcorr.results import profile_note
from scipy.integrate import solve_ivp

TAN70 = np.tan(np.radians(70.0))
# (kind, radius, centre, convex) or (kind, slope), and the end: a y (mm) or None = the tangent
# point with the next piece; heights h out of the material (rail: above the crown; wheel: radius
# minus r0), mm
CHN60_HALF = [  # from the rail axis towards the gauge side (-y)
    ("arc", 300.0, (0.0, -300.0), True, None),
    ("arc", 80.0, (-7.344, -80.123), True, None),
    ("arc", 13.0, (-22.409, -14.838), True, None),
    ("line", 20.0, -36.5),
]
LMA = [  # from the flange back (y = -70 mm) to the field side
    ("arc", 25.0, (-45.0, 6.619), True, None),
    ("arc", 12.0, (-54.0, 16.0), True, None),
    ("arc", 15.0, (-54.361, 13.022), True, None),
    ("line", -TAN70, None),
    ("arc", 14.0, (-24.898, 16.863), False, None),
    ("arc", 90.0, (-5.5, 90.346), False, None),
    ("arc", 450.0, (15.5, 449.733), False, None),
    ("line", -1 / 40, 30.0),
    ("line", -1 / 15, 60.0),
    ("line", -1.0, 65.0),
]
# LMA flange zone: wheel y below the point of the R14 root where the slope is 45 degrees
FLANGE_ZONE_Y = (-24.898 - 14.0 / np.sqrt(2.0)) * 1e-3


def _arc_h(y, r, c, convex):
    s = np.sqrt(np.maximum(r * r - (y - c[0]) ** 2, 0.0))
    return c[1] + s if convex else c[1] - s


def _tangent_y(p, q, y0, h0):
    if p[0] == "arc" and q[0] == "arc":  # on the line of the centres
        (_, r1, c1, v1, _), (_, r2, c2, v2, _) = p, q
        d = np.subtract(c2, c1)
        t = r1 / np.hypot(*d) if (v1 != v2 or r1 >= r2) else 1.0 - r2 / np.hypot(*d)
        return c1[0] + t * d[0]
    if p[0] == "arc":  # arc -> line: where the arc's slope is the line's
        (_, r, c, v, _), m = p, q[1]
        u = m * r / np.sqrt(1 + m * m)
        return c[0] - u if v else c[0] + u
    m, c = p[1], q[2]  # line -> arc: foot of the perpendicular from the centre
    return y0 + ((c[0] - y0) + m * (c[1] - h0)) / (1 + m * m)


def _chain(y, start, pieces):
    """Heights (mm) at y (mm); each piece moved along h to start where the previous one ends."""
    h = np.full_like(y, np.nan)
    y0, p0 = start, pieces[0]
    h0 = _arc_h(y0, p0[1], p0[2], p0[3])
    for k, p in enumerate(pieces):
        end = p[-1] if p[-1] is not None else _tangent_y(p, pieces[k + 1], y0, h0)
        m = (y >= min(y0, end)) & (y <= max(y0, end))
        if p[0] == "arc":
            off = h0 - _arc_h(y0, p[1], p[2], p[3])
            h[m] = _arc_h(y[m], p[1], p[2], p[3]) + off
            h1 = _arc_h(end, p[1], p[2], p[3]) + off
        else:
            h[m] = h0 + p[1] * (y[m] - y0)
            h1 = h0 + p[1] * (end - y0)
        y0, h0 = end, h1
    return h


def chn60_points(inclination=0.0, step=0.005):
    """CHN60 (y, z) in m, z down, canted towards the gauge side and re-levelled to its top."""
    yn = np.linspace(-36.5, 0.0, int(round(36.5 / step)) + 1)
    hn = _chain(yn, 0.0, CHN60_HALF)
    y = np.concatenate([yn, -yn[-2::-1]])
    z = -np.concatenate([hn, hn[-2::-1]])
    a = np.arctan(inclination)
    yr, zr = np.cos(a) * y + np.sin(a) * z, -np.sin(a) * y + np.cos(a) * z
    return yr * 1e-3, (zr - zr.min()) * 1e-3


def lma_points(step=0.005):
    """LMA (y, z) in m, z = radius - r0."""
    y = np.linspace(-70.0, 65.0, int(round(135.0 / step)) + 1)
    return y * 1e-3, _chain(y, -70.0, LMA) * 1e-3


class BruteForce:
    """Rigid contact at zero yaw on the raw points (the layout of the module doc)."""

    def __init__(self, gauge=1.437, b2b=1.353, r0=0.4575, inclination=1 / 40):
        self.yr, self.zr = chn60_points(inclination)
        self.yw, self.zw = lma_points()
        top = np.argmin(self.zr)
        g = slice(0, top + 1)
        yg = np.interp(0.014, self.zr[g][::-1], self.yr[g][::-1])
        self.y_rail0, self.u0, self.r0 = 0.5 * gauge - yg, 0.5 * b2b + 0.070, r0
        self.rail_slope = np.gradient(self.zr, self.yr)

    def gaps(self, y, roll, side):
        u, r = side * (self.u0 + self.yw), self.r0 + self.zw
        ty = y + u * np.cos(roll) - r * np.sin(roll)
        tz = -self.r0 + u * np.sin(roll) + r * np.cos(roll)
        yr = side * ty - self.y_rail0
        ok = (yr > self.yr[0]) & (yr < self.yr[-1])
        g = np.full_like(yr, np.inf)
        g[ok] = np.interp(yr[ok], self.yr, self.zr) - tz[ok]
        return g, yr

    def solve(self, y):
        def f(roll):
            return self.gaps(y, roll, 1.0)[0].min() - self.gaps(y, roll, -1.0)[0].min()

        a, b = -0.05, 0.05
        fa = f(a)
        for _ in range(44):  # to 0.1 rad / 2^44 = 6e-15 rad
            m = 0.5 * (a + b)
            fm = f(m)
            a, b, fa = (m, b, fm) if fm * fa > 0 else (a, m, fa)
        roll = 0.5 * (a + b)
        out = {"roll": roll}
        for side, name in ((1.0, "right"), (-1.0, "left")):
            g, yr = self.gaps(y, roll, side)
            k = int(np.argmin(g))
            # parabola through the three lowest samples: sub-grid position t (in samples)
            g0, g1, g2 = g[k - 1], g[k], g[k + 1]
            t = 0.5 * (g0 - g2) / (g0 - 2 * g1 + g2) if g0 - 2 * g1 + g2 > 0 else 0.0
            wy = np.interp(k + t, np.arange(g.size), self.yw)
            ry = np.interp(k + t, np.arange(g.size), yr)
            out[name] = {
                "gap": g,
                "wheel_y": wy,
                "rail_y": ry,
                "radius": self.r0 + np.interp(wy, self.yw, self.zw),
                "angle": np.arctan(-np.interp(ry, self.yr, self.rail_slope)),
                "flange_gap": g[self.yw < FLANGE_ZONE_Y].min() - g1,
            }
        out["drr"] = out["right"]["radius"] - out["left"]["radius"]
        return out


SHIFTS = np.arange(0.0, 12.01, 1.0) * 1e-3


@pytest.fixture(scope="module")
def engine():
    return geometry.wheelset_contact("jin2006-chn", SHIFTS)


@pytest.fixture(scope="module")
def brute():
    return BruteForce()


def _normal_error(ds, exact):
    """Distance normal to the profile between the engine's spline and the exact chain, m."""
    return np.abs(ds["z_at"].values - exact) / np.sqrt(1 + ds["slope_at"].values ** 2)


def _near(y, points, width=0.5):
    return np.any(np.abs(y[:, None] - np.asarray(points)[None, :]) < width, axis=1)


def test_built_in_profiles_are_the_arc_facts():
    """The engine's spline through its generated samples (0.1 mm apart) is the independent arc
    chain: to 1 nm inside the pieces; within 0.5 mm of a junction the C2 spline rounds the jump of
    curvature (up to 77 1/m, R13 to the 1:20 side) over a few samples, by ~ dk h^2 / 50 = 0.02
    µm; within 1 mm of the two declared corners of the LMA tread (30, 60 mm) it rounds the kink."""
    y = np.linspace(-36.4, 36.4, 20001)  # mm
    r = geometry.profile("CHN60", "rail", at=y * 1e-3)
    err = _normal_error(r, -_chain(-np.abs(y), 0.0, CHN60_HALF) * 1e-3)
    joints = _near(np.abs(y), [10.015, 25.332, 35.393])
    assert err[~joints].max() < 1e-9 and err.max() < 2e-8, (err[~joints].max(), err.max())
    y = np.linspace(-69.9, 64.9, 20001)
    w = geometry.profile("LMA", "wheel", at=y * 1e-3)
    err = _normal_error(w, _chain(y, -70.0, LMA) * 1e-3)
    joints = _near(y, [-62.308, -52.557, -40.265, -38.053, -28.471, -10.75, 4.2535])
    corners = _near(y, [30.0, 60.0], width=1.0)
    assert err[~(joints | corners)].max() < 1e-9 and err[~corners].max() < 2e-8
    assert w.attrs["flange_back_y"] == pytest.approx(-0.070, abs=1e-12)


def test_roll_rolling_radius_difference_and_contact_angle(engine, brute):
    for i, y in enumerate(SHIFTS):
        b = brute.solve(y)
        # roll: to 5e-5 relative (the brute force balances the raw sample minima of the gaps,
        # 5 µm apart: its own resolution, measured 1e-5)
        assert abs(float(engine["roll"][i]) - b["roll"]) < 5e-5 * abs(b["roll"]) + 1e-12, y
        for name in ("right", "left"):
            e = engine.isel(lateral_shift=i).sel(wheel=name)
            p = e.isel(point=int(e["active_point"]))
            q = b[name]
            # the same point to 1 µm on the wheel (the parabola refines the 5 µm grid; measured
            # 0.1 µm), hence the radius to 0.5 µm (on the 70 degree flank 1 µm laterally is
            # 2.7 µm of radius, measured 0.05 µm) and the contact angle to 0.1 mrad (1 µm on the
            # R13 gauge corner turns the normal by 0.08 mrad)
            assert abs(float(p["wheel_y"]) - q["wheel_y"]) < 1e-6, (y, name)
            assert abs(float(p["rolling_radius"]) - q["radius"]) < 0.5e-6, (y, name)
            assert abs(float(p["contact_angle"]) - q["angle"]) < 1e-4, (y, name)
        drr = float(engine["rolling_radius_difference"][i])
        assert abs(drr - b["drr"]) < 0.5e-6, (y, drr, b["drr"])


def test_tread_rolls_on_the_1_40_cone_below_2_5_mm(brute):
    """Closed form: centred, the LMA's 1:40 cone (wheel y 4.25-30 mm) touches the rail canted 1:40
    where the canted crown's slope is 1:40, the crown's original apex (rail y = 0, track y = u_c).
    Shifted by y, with roll phi, each contact moves on its R300 crown by R phi (the rolled cone's
    slope is 1/40 + phi) and on its wheel by y - (R + r0) phi, so, to first order in phi,
    Δr = 2 g (y - (R + r0) phi); the rails' contact heights then differ by 2 g R phi, and equal
    gaps give phi = -Δr / (2 (u_c + g R)). Together: Δr = 2 g y / (1 - g (R + r0) / (u_c + g R)),
    g = 1/40, R = 0.3 m; exact up to second-order terms (g^2 / 2 = 3e-4 relative)."""
    g, radius, r0, uc = 1 / 40, 0.300, 0.4575, brute.y_rail0
    ys = np.array([0.5, 1.0, 1.5, 2.0, 2.5]) * 1e-3
    ds = geometry.wheelset_contact("jin2006-chn", ys)
    wy = ds.sel(point="tread")["wheel_y"].values
    assert np.all((wy > 4.2535e-3) & (wy < 30e-3))  # on the cone, both wheels
    expected = 2 * g * ys / (1 - g * (radius + r0) / (uc + g * radius))
    np.testing.assert_allclose(ds["rolling_radius_difference"].values, expected, rtol=5e-4)
    np.testing.assert_allclose(ds["roll"].values, -expected / (2 * (uc + g * radius)), rtol=5e-4)


def test_flange_contact_onset(brute):
    onset = geometry.flange_contact_onset("jin2006-chn", "right")
    # the independent solver: no flange contact 10 µm before the engine's onset, flange contact
    # 10 µm after it
    before, after = brute.solve(onset - 10e-6), brute.solve(onset + 10e-6)
    assert before["right"]["flange_gap"] > 0.0
    assert after["right"]["wheel_y"] < FLANGE_ZONE_Y
    assert 0.0095 < onset < 0.0105  # 10.13 mm (docs/validation.md)


def _ode_conicity(sc, amplitude=3e-3, step=0.025e-3):
    """tan(gamma_e) from the wavelength of y'' = -Δr(y) / (2 e0 r0), Δr the engine's function."""
    ys = np.arange(0.0, amplitude + 0.5 * step, step)
    dr = geometry.wheelset_contact(sc, ys)["rolling_radius_difference"].values
    e0 = 0.5 * sc["vehicle"]["back_to_back"] + 0.070
    r0 = sc["vehicle"]["nominal_rolling_radius"]

    def delta_r(y):  # odd, linear between the samples
        return np.sign(y) * np.interp(abs(y), ys, dr)

    def rhs(_, s):
        return [s[1], -delta_r(s[0]) / (2 * e0 * r0)]

    def crossing(_, s):
        return s[0]

    crossing.direction = -1
    sol = solve_ivp(
        rhs, (0, 500.0), [amplitude, 0.0], events=crossing, rtol=1e-11, atol=1e-14, max_step=0.05
    )
    quarter = sol.t_events[0][0]
    return e0 * r0 * (2 * np.pi / (4 * quarter)) ** 2


@pytest.mark.parametrize("name", ["jin2006", "jin2006-chn"])
def test_equivalent_conicity_matches_the_kinematic_wavelength(name):
    """Engine (quadrature of the wavelength integral) against the ODE's wavelength on the same
    piecewise-linear Δr: both are exact for it up to their tolerances (ODE rtol 1e-11; 4096
    midpoint nodes on a smooth integrand), so 1e-6 relative. (A Δr with a jump, where the ODE
    solver crawls, is checked against its closed form in the Rust unit tests.)"""
    sc = load_scenario(name)
    c = geometry.equivalent_conicity(sc, 3e-3)
    assert c == pytest.approx(_ode_conicity(sc), rel=1e-6)


def test_equivalent_conicity_input_errors():
    with pytest.raises(Exception, match="amplitude = -0.001 m: must be > 0"):
        geometry.equivalent_conicity("jin2006-chn", -1e-3)


def test_preset_and_profile_note_name_the_chinese_profiles():
    sc = load_scenario("jin2006-chn")
    assert sc["vehicle"]["wheel_profile"] == "LMA" and sc["rail"]["rail_profile"] == "CHN60"
    assert sc["curve"]["gauge"] == 1.437 and sc["vehicle"]["back_to_back"] == 1.353
    assert sc["curve"]["rail_inclination"] == 0.025
    note = profile_note(sc)
    assert note.startswith("wheel profile LMA on rail profile CHN60 (canted 1:40)")
    assert "Legend19960404/Wheel-Rail-Interaction-Dataset" in note and "VTCM_simulation" in note
    assert profile_note("jin2006").startswith("wheel profile S1002 on rail profile UIC60")
    ds = geometry.wheelset_contact(sc, [0.0])
    assert ds.attrs["wheel_profile"] == "LMA" and ds.attrs["rail_profile"] == "CHN60"
    assert ds.attrs["profile_substitution"] == "LMA stands in for the paper's LM wheel"


def test_a_passage_on_the_chinese_profiles_names_them():
    """A short passage (0.1 m, the small table of test_passage.py) runs on LMA/CHN60 and its
    result says which profiles it used."""
    sc = load_scenario("jin2006-chn").replace(curve={"tangent_length": 0.5})
    ds = railcorr.run(sc, start=1.2, end=1.3, table=(6e-3, 61, 10e-3, 5))
    assert ds.attrs["profile_note"] == profile_note(sc)
    assert "LMA" in ds.attrs["profile_note"] and "CHN60" in ds.attrs["profile_note"]
    assert np.all(np.isfinite(ds["normal_load"].values))

"""The tangential-force models of the dynamics (``contact.creep_model``) against Kalker's linear
theory, full slip, antisymmetry, and railcorr's exact solver at the contact patches of the
default passage (figures in docs/validation.md "Creep forces").

Sources: Kalker, Three-Dimensional Elastic Bodies in Rolling Contact (1990), Table E3 (through
railcorr.contact.kalker_coefficients, nu = 0.3); Kalker, "A fast algorithm for the simplified
theory of rolling contact", Vehicle System Dynamics 11 (1982) (FASTSIM); Kalker, "Book of
tables for the Hertzian creep-force law" (1996) and CONTACT's usetab_table.f90 (the table);
Shen, Hedrick & Elkins (1983). The "kalker-table" model is read from the disk cache
($RAILCORR_CACHE or ~/.cache/railcorr) or built once (about a minute on two cores)."""

import math

import pytest
from railcorr import contact, geometry

G, NU, MU = 7.8125e10, 0.3, 0.3
MODELS = ("shen-hedrick-elkins", "fastsim", "kalker-table")
EACH_MODEL = [pytest.param(m, marks=pytest.mark.slow) if m == "kalker-table" else m for m in MODELS]
"""The models as test parameters: the table's are slow, for it is built on first use (1-4 minutes
on two cores) in the test run's own cache (tests/conftest.py)."""
# Allowed deviation from Table E3 at small creepage: SHE and FASTSIM reproduce it by
# construction; the table is its solver's linear theory (10/20 elements, Richardson), within
# 3 % of Table E3 for C11, C22 and 6 % for C23 (docs/validation.md).
LINEAR_TOL = {
    "shen-hedrick-elkins": (2e-3, 2e-3),
    "fastsim": (1e-6, 1e-6),
    "kalker-table": (0.03, 0.06),
}


def forces(model, xi=0.0, eta=0.0, phi=0.0, n=4.1e4, a=5e-3, b=4e-3):
    return geometry.creep_forces(xi, eta, phi, n, a, b, G, NU, MU, model=model)


@pytest.mark.parametrize("model", EACH_MODEL)
def test_small_creepage_is_kalker_linear(model):
    a, b = 5e-3, 4e-3
    c11, c22, c23, _ = contact.kalker_coefficients(a / b, NU)
    tol_f, tol_s = LINEAR_TOL[model]
    tiny = 1e-8
    assert forces(model, xi=tiny)["fx"] == pytest.approx(-G * a * b * c11 * tiny, rel=tol_f)
    assert forces(model, eta=tiny)["fy"] == pytest.approx(-G * a * b * c22 * tiny, rel=tol_f)
    c = math.sqrt(a * b)
    f = forces(model, phi=100 * tiny)
    assert f["fy"] == pytest.approx(-G * a * b * c * c23 * 100 * tiny, rel=tol_s)


@pytest.mark.parametrize("model", EACH_MODEL)
def test_full_slip_and_antisymmetry(model):
    n = 4.1e4
    for cr in [(0.05, 0.0, 0.0), (0.0, -0.05, 0.0), (0.03, 0.04, 0.0)]:
        f = forces(model, *cr, n=n)
        # full slip |F| = mu N (the exact theory to 1e-4: nu couples the slip directions)
        assert math.hypot(f["fx"], f["fy"]) == pytest.approx(MU * n, rel=2e-3)
    for cr in [(2e-3, -1e-3, 0.8), (-1e-3, 1.7e-2, 2.5), (0.0, 0.0, 3.0)]:
        p = forces(model, *cr)
        m = forces(model, *(-v for v in cr))
        for k in ("fx", "fy", "mz"):
            assert m[k] == pytest.approx(-p[k], rel=1e-12, abs=1e-9)


# Patches of the default passage (the default preset's leading outer wheel, S1002 on UIC60
# 1:40; semi-axes a = a_unit N^(1/3), b = b_unit N^(1/3) from geometry.table_lookup):
# - gauge corner: N = 41 kN, phi = 1 1/m, (xi, eta) chosen so that SHE gives
#   (Fx, Fy)/(mu N) = (-0.54, -0.84), the saturation found at the gauge corner;
# - gauge corner of today's run in the circle (wheel 1, medians over 100-140 m);
# - flange (delta = 1.17 rad, lateral shift -11 mm): N = 11.2 kN (today's flange load),
#   phi = sin(delta)/r = 1.94 1/m, with today's eta = 2.0e-3 and the geometry's 1.7e-2,
#   xi = 0.
GAUGE = (1.897e-4, 7.157e-5)
FLANGE = (3.304e-4, 1.427e-5)


def gauge_corner_patch():
    n, phi = 41e3, 1.0
    a, b = (u * n ** (1 / 3) for u in GAUGE)
    c11, c22, c23, _ = contact.kalker_coefficients(a / b, NU)
    fx, fy = 0.54, 0.84
    mag = math.hypot(fx, fy)
    u = 3 * (1 - (1 - mag) ** (1 / 3))  # SHE: u - u^2/3 + u^3/27 = |F|/(mu N)
    m = u * MU * n / (G * a * b)
    xi = m * fx / mag / c11
    eta = (m * fy / mag - math.sqrt(a * b) * c23 * phi) / c22
    return xi, eta, phi, n, a, b


def patch(units, n, xi, eta, phi):
    a, b = (u * n ** (1 / 3) for u in units)
    return xi, eta, phi, n, a, b


PATCHES = {
    "gauge corner (saturated)": gauge_corner_patch(),
    "gauge corner (run)": patch(GAUGE, 62.6e3, -2.73e-3, 4.98e-3, 1.056),
    "flange (eta 2.0e-3)": patch(FLANGE, 11.2e3, 0.0, 2.0e-3, math.sin(1.167) / 0.4743),
    "flange (eta 1.7e-2)": patch(FLANGE, 11.2e3, 0.0, 1.7e-2, math.sin(1.167) / 0.4743),
}


def normalised(f, n, a, b):
    return (f["fx"] / (MU * n), f["fy"] / (MU * n), f["mz"] / (MU * n * math.sqrt(a * b)))


@pytest.mark.slow  # the table (EACH_MODEL)
@pytest.mark.parametrize("name", PATCHES)
def test_models_against_the_exact_solver_at_the_passage_patches(name):
    xi, eta, phi, n, a, b = PATCHES[name]
    args = (xi, eta, phi, n, a, b, G, NU, MU)
    exact = normalised(geometry.creep_forces_exact(*args), n, a, b)
    fine = normalised(geometry.creep_forces_exact(*args, resolution=(24, 48)), n, a, b)
    got = {m: normalised(geometry.creep_forces(*args, model=m), n, a, b) for m in MODELS}
    print(f"\n{name}: a/b = {a / b:.2f}, exact 10/20 {exact}, 24/48 {fine}")
    for m, v in got.items():
        print(f"  {m}: {tuple(round(x, 3) for x in v)}")
    # the solver's own resolution error at these patches (Richardson 10/20 vs 24/48)
    assert all(abs(u - v) < 0.02 for u, v in zip(exact[:2], fine[:2], strict=True))
    # the table: within its interpolation error of the direct solve (docs/validation.md)
    t = got["kalker-table"]
    assert abs(t[0] - exact[0]) < 0.03 and abs(t[1] - exact[1]) < 0.03, (t, exact)
    assert abs(t[2] - exact[2]) < 0.06 * max(1.0, math.sqrt(a / b)), (t, exact)
    if name.startswith("gauge corner"):
        # SHE's spin moment has the wrong sign at the gauge corner
        assert got["shen-hedrick-elkins"][2] * exact[2] < 0
        assert got["fastsim"][2] * exact[2] > 0
    # SHE overestimates the lateral force where the spin is large
    assert abs(got["shen-hedrick-elkins"][1]) > abs(exact[1]) - 0.005

"""Alignment and vehicle statics through the Python API (engine: track/alignment.rs,
vehicle/mod.rs)."""

import math

import numpy as np
import pytest
import scipy.linalg
from railcorr import _core
from railcorr.alignment import alignment
from railcorr.errors import RailcorrError, ScenarioError
from railcorr.scenario import load_scenario


def test_alignment_of_the_paper_case():
    """Paper Section 2.1: 80 m transition + 100 m circle of R0 = 300 m, 100 mm cant (plus the
    10 m tangent run-in of the preset): 190 m; linear ramps; sin phi = h / (2 a0)."""
    ds = alignment("jin2006", step=0.5)
    assert ds.attrs["total_length"] == 190.0
    assert ds.distance.attrs["units"] == "m" and ds.curvature.attrs["units"] == "1/m"
    mid = ds.sel(distance=50.0)
    assert float(mid.curvature) == pytest.approx(0.5 / 300.0, rel=1e-12)
    assert float(mid.superelevation) == pytest.approx(0.05, rel=1e-12)
    circ = ds.sel(distance=150.0)
    assert float(circ.phi_se) == pytest.approx(math.asin(0.1 / 1.493), rel=1e-12)
    assert str(circ.zone.values) == "circular"
    assert str(ds.sel(distance=5.0).zone.values) == "tangent"
    # 0.986 m/s^2 uncompensated on the circle at 80 km/h: cant deficiency about 150 mm.
    assert float(circ.cant_deficiency) == pytest.approx(0.150, abs=1e-3)


def test_left_curve_mirrors():
    sc = load_scenario("jin2006").replace(curve={"direction": "left"})
    left = alignment(sc, s=[50.0, 150.0])
    right = alignment("jin2006", s=[50.0, 150.0])
    np.testing.assert_array_equal(left.curvature.values, -right.curvature.values)
    np.testing.assert_array_equal(left.phi_se.values, -right.phi_se.values)


def test_vehicle_static_loads():
    """(M_c + M_t + 2 M_w) g / 4 = 55.9 kN per wheel for Table 2; static state is the reference."""
    out = _core.vehicle_static(load_scenario("jin2006").to_json())
    w0 = (17000 + 3000 + 2 * 1400) * 9.81 / 4
    assert out["static_wheel_load"] == pytest.approx(w0, rel=1e-12)
    np.testing.assert_allclose(out["wheel_loads"], w0, rtol=1e-6)
    assert np.max(np.abs(out["state"])) < 1e-12
    assert len(out["dof_names"]) == 18
    f = out["natural_frequencies"]
    assert len(f) == 8 and f[0] > 0.1 and f[-1] < 100.0


def test_bad_input_is_one_line():
    with pytest.raises(ScenarioError, match="vehicle.bogie_height_above_axle"):
        _core.vehicle_static(
            load_scenario("jin2006").replace(vehicle={"bogie_height_above_axle": -1.0}).to_json()
        )
    with pytest.raises(RailcorrError, match="step"):
        alignment("jin2006", step=-1.0)


def _lateral_roll_frequencies(sc) -> np.ndarray:
    """Undamped natural frequencies (Hz) of the car body's and the bogie's lateral and roll
    motions on the suspensions, the wheelsets held: the 4 x 4 problem K q = w^2 M q in
    q = (y_c, phi_c, y_t, phi_t), assembled here from Table 2's springs and their attachment
    points, independently of the engine's equations (Eqs. 1-13) and of its Jacobian.

    Small rotation phi about x (z down, right-handed) moves a point (y, z) of a body by
    (-z phi, y phi). The secondary springs (two, K_cy lateral, K_cz vertical, at y = +-d_s) sit
    H_cB below the car's centre (z = +H_cB) and H_Bt above the bogie's (z = -H_Bt); the primary
    springs (four, K_fy, K_fz, at y = +-d_w) H_tw below the bogie's centre, on the held axles.
    Each spring's preload (P_s = M_c g / 2 on a secondary, P_f = (M_c + M_t) g / 4 on a primary)
    acts at its attachment point as displaced by the body's roll: a vertical force F at the
    lateral offset -z phi gives the body the roll moment -z phi F, a negative stiffness
    -P z where the spring pushes the body from below (Johnson's P-delta; the overturning moment
    M_c g H_cB phi_c of the car on its secondary)."""
    v, pr, se = sc["vehicle"], sc["primary"], sc["secondary"]
    g = sc["operation"]["gravity"]
    mc, mt = v["car_mass"], v["bogie_mass"]
    hcb, hbt, htw = (
        v["car_height_above_secondary"],
        v["secondary_height_above_bogie"],
        v["bogie_height_above_axle"],
    )
    ds_, dw = v["secondary_half_spacing"], v["primary_half_spacing"]
    ps, pf = mc * g / 2.0, (mc + mt) * g / 4.0
    k = np.zeros((4, 4))
    lat_s = np.array([1.0, -hcb, -1.0, -hbt])  # car point's minus bogie point's lateral motion
    k += 2.0 * se["stiffness_lateral"] * np.outer(lat_s, lat_s)
    roll_s = np.array([0.0, 1.0, 0.0, -1.0])  # vertical motion at y = d_s, per metre of d_s
    k += 2.0 * se["stiffness_vertical"] * ds_**2 * np.outer(roll_s, roll_s)
    lat_p = np.array([0.0, 0.0, 1.0, -htw])
    k += 4.0 * pr["stiffness_lateral"] * np.outer(lat_p, lat_p)
    k[3, 3] += 4.0 * pr["stiffness_vertical"] * dw**2
    k[1, 1] -= 2.0 * ps * hcb  # the secondary pushes the car up from H_cB below its centre
    k[3, 3] -= 2.0 * ps * hbt  # the car presses down on the bogie H_Bt above its centre
    k[3, 3] -= 4.0 * pf * htw  # the primary pushes the bogie up from H_tw below its centre
    m = np.diag([mc, v["car_roll_inertia"], mt, v["bogie_roll_inertia"]])
    w2 = scipy.linalg.eigh(k, m, eigvals_only=True)
    return np.sqrt(w2) / (2.0 * np.pi)


def test_lateral_and_roll_frequencies_against_an_independent_eigen_solution():
    """The four lateral-roll frequencies of the car and bogie on the held wheelsets (lower and
    upper sway of the car, the bogie's two) are among the engine's eight natural frequencies
    (``vehicle_static``: its Jacobian's symmetric eigenproblem; the other four, bounce, pitch
    and yaw, are checked against closed forms in the engine's tests), to 1e-6 relative: the same
    linear model, round-off apart."""
    sc = load_scenario("jin2006")
    want = _lateral_roll_frequencies(sc)
    got = np.asarray(_core.vehicle_static(sc.to_json())["natural_frequencies"])
    for f in want:
        rel = np.min(np.abs(got - f)) / f
        assert rel < 1e-6, f"{f:.6f} Hz not among {got} (rel. {rel:.2e})"
    # Table 2's car: lower sway about 0.4 Hz, upper sway near 1 Hz
    assert 0.3 < want[0] < 0.6 and 0.7 < want[1] < 1.2, want

"""Alignment and vehicle statics through the Python API (engine: track/alignment.rs,
vehicle/mod.rs)."""

import math

import numpy as np
import pytest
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

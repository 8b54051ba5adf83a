"""The quantities a multibody-dynamics user reads first, recorded by the engine at every time
step before the histories are filtered and sampled (crates/railcorr/src/dynamics/passage/
record.rs): Y/Q per wheel, the wear number T gamma per wheel and patch, the traction
coefficient and friction utilisation of each patch, and the surface fatigue index of Ekberg,
Kabo & Andersson (2002). Each is checked against its definition evaluated on the recorded
forces, creepages and semi-axes of the same samples; since the engine forms them before its
anti-aliasing filter and the test after it, the two differ by the filter acting on products of
fluctuating signals: tolerance 2 % of the quantity's largest magnitude (the paper's case in the
circle, loads fluctuating by ~10 % at the corrugation's 740 Hz)."""

import numpy as np
import pytest

pytestmark = pytest.mark.slow  # one passage of the paper's case in the circle


@pytest.fixture(scope="module")
def ds(paper_case_passage):
    # the last four fifths: the first carries the start of the run (steady curving, the
    # filter's start-up)
    d = paper_case_passage
    return d.isel(time=slice(d.sizes["time"] // 5, None))


def close(got, want, what):
    scale = float(np.max(np.abs(want)))
    err = float(np.max(np.abs(got - want)))
    assert scale > 0 and err <= 0.02 * scale, f"{what}: max |error| {err:.3g} of {scale:.3g}"


def test_derailment_quotient_is_y_over_q_towards_the_track_centre(ds):
    q = ds["wheel_force_vertical"].values
    towards = np.array([1.0, -1.0, 1.0, -1.0])  # wheels 1, 3 left; 2, 4 right
    want = towards * ds["wheel_force_lateral"].values / q
    close(ds["derailment_quotient"].values, want, "Y/Q")
    # the leading wheelset flanges on the high (left) rail in the circle: wheel 1's Y/Q is the
    # largest, positive, and far below Nadal's limit (~0.8-1.2)
    yq = ds["derailment_quotient"].mean("time").values
    assert yq[0] == yq.max() and 0.1 < yq[0] < 0.8, yq


def test_wear_number_is_the_creep_forces_work_per_metre(ds):
    p = {
        k: ds[f"patch_{k}"].values
        for k in (
            "tangential_force_longitudinal",
            "tangential_force_lateral",
            "spin_moment",
            "creepage_longitudinal",
            "creepage_lateral",
            "creepage_spin",
        )
    }
    want = -(
        p["tangential_force_longitudinal"] * p["creepage_longitudinal"]
        + p["tangential_force_lateral"] * p["creepage_lateral"]
        + p["spin_moment"] * p["creepage_spin"]
    )
    close(ds["patch_wear_number"].values, want, "patch T gamma")
    np.testing.assert_allclose(
        ds["wear_number"].values,
        ds["patch_wear_number"].sum("patch").values,
        rtol=0,
        atol=1e-9 * float(np.abs(ds["wear_number"]).max()),
    )
    assert float(ds["patch_wear_number"].min()) > -0.02 * float(ds["patch_wear_number"].max())


def test_traction_coefficient_utilisation_and_surface_fatigue_index(ds):
    sc = ds.attrs["scenario"]
    import json

    c = json.loads(sc)["contact"]
    n = ds["patch_normal_load"].values
    loaded = n > 0.05 * n.max()
    f = np.hypot(
        ds["patch_tangential_force_longitudinal"].values,
        ds["patch_tangential_force_lateral"].values,
    )
    tc = ds["patch_traction_coefficient"].values
    close(tc[loaded], f[loaded] / n[loaded], "traction coefficient")
    close(
        ds["patch_friction_utilisation"].values[loaded],
        tc[loaded] / c["friction_static"],
        "friction utilisation",
    )
    # FI = f - k / p0 with the Hertzian maximum pressure p0 = 3 N / (2 pi a b): the distance
    # beyond the shakedown limit f = k / p0 of Johnson's map (Ekberg et al. 2002, Eq. 1)
    a = ds["patch_semi_axis_longitudinal"].values
    b = ds["patch_semi_axis_lateral"].values
    p0 = 3 * n[loaded] / (2 * np.pi * a[loaded] * b[loaded])
    want = tc[loaded] - c["shear_yield_stress"] / p0
    close(ds["patch_surface_fatigue_index"].values[loaded], want, "surface fatigue index")
    # saturated patches (wheel 1's flange) sit at 1; the anti-aliasing filter's ripple on the
    # sampled history may lift it by a little (measured 0.2 %)
    u = ds["patch_friction_utilisation"].values
    assert u.max() <= 1.01 and np.median(u[:, 0, 1]) == pytest.approx(1.0, abs=1e-3), u.max()

//! Binding of the track alignment and the half-car vehicle model. Conversions only.

use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railcorr::track::alignment::{Alignment, AlignmentPoint};
use railcorr::vehicle::Vehicle;

/// The alignment of a scenario at distances `s` (m from the start of the tangent): dict of
/// arrays (curvature 1/m, curvature_rate 1/m^2, heading rad, superelevation m, phi_se rad,
/// dphi_se_ds rad/m, d2phi_se_ds2 rad/m^2, rise m, uncompensated_acc m/s^2, cant_deficiency m,
/// zone 0 tangent | 1 transition | 2 circular) and the scalars total_length, transition_start,
/// transition_end (m).
#[pyfunction]
fn alignment<'py>(
    py: Python<'py>,
    scenario_json: &str,
    s: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = crate::parse_scenario(scenario_json)?;
    let al = Alignment::from_scenario(&sc).map_err(crate::scenario_err)?;
    let pts: Vec<AlignmentPoint> = s.as_slice()?.iter().map(|&x| al.at(x)).collect();
    let d = PyDict::new(py);
    let col = |f: fn(&AlignmentPoint) -> f64| pts.iter().map(f).collect::<Vec<_>>();
    d.set_item("curvature", col(|p| p.curvature).into_pyarray(py))?;
    d.set_item("curvature_rate", col(|p| p.curvature_rate).into_pyarray(py))?;
    d.set_item("heading", col(|p| p.heading).into_pyarray(py))?;
    d.set_item("superelevation", col(|p| p.superelevation).into_pyarray(py))?;
    d.set_item("phi_se", col(|p| p.phi_se).into_pyarray(py))?;
    d.set_item("dphi_se_ds", col(|p| p.dphi_se_ds).into_pyarray(py))?;
    d.set_item("d2phi_se_ds2", col(|p| p.d2phi_se_ds2).into_pyarray(py))?;
    d.set_item("rise", col(|p| p.rise).into_pyarray(py))?;
    d.set_item(
        "uncompensated_acc",
        col(|p| p.uncompensated_acc).into_pyarray(py),
    )?;
    d.set_item(
        "cant_deficiency",
        col(|p| p.cant_deficiency).into_pyarray(py),
    )?;
    let zone: Vec<i64> = pts.iter().map(|p| p.zone as i64).collect();
    d.set_item("zone", zone.into_pyarray(py))?;
    let (t0, t1) = al.transition_bounds();
    d.set_item("total_length", al.total_length())?;
    d.set_item("transition_start", t0)?;
    d.set_item("transition_end", t1)?;
    Ok(d)
}

/// Static equilibrium of the half car on straight track: dict of state (18, m or rad),
/// dof_names, wheel_loads (4, N), static_wheel_load (N), natural_frequencies (Hz, car body and
/// bogie on the suspensions with the wheelsets held).
#[pyfunction]
fn vehicle_static<'py>(py: Python<'py>, scenario_json: &str) -> PyResult<Bound<'py, PyDict>> {
    let sc = crate::parse_scenario(scenario_json)?;
    let veh = Vehicle::new(&sc).map_err(crate::scenario_err)?;
    let (x, loads) = veh.static_state();
    let (freq, _) = veh.natural_frequencies_on_rigid_wheelsets();
    let d = PyDict::new(py);
    d.set_item("state", x.to_vec().into_pyarray(py))?;
    d.set_item("dof_names", Vehicle::DOF_NAMES.to_vec())?;
    d.set_item("wheel_loads", loads.to_vec().into_pyarray(py))?;
    d.set_item("static_wheel_load", veh.static_wheel_load())?;
    d.set_item("natural_frequencies", freq.into_pyarray(py))?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(alignment, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_static, m)?)?;
    Ok(())
}

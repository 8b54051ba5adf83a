//! Binding of the rail irregularities (corrugation, dent, roughness). Conversions only.

use numpy::{IntoPyArray, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use railcorr::surface::excitation::Excitation;

/// The initial vertical irregularity (m, material missing > 0) of engine rail `rail` (0 left,
/// 1 right) of the scenario (JSON text) on the grid `s` (m along the track) x `y` (m across the
/// head, rail profile frame): array (len(s), len(y)). `Excitation::initial_vertical_on`.
#[pyfunction]
fn initial_depth<'py>(
    py: Python<'py>,
    scenario_json: &str,
    rail: usize,
    s: PyReadonlyArray1<'py, f64>,
    y: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyAny>> {
    if rail > 1 {
        return Err(crate::engine_err(format!(
            "rail = {rail}: must be 0 (left) or 1 (right)"
        )));
    }
    let sc = crate::parse_scenario(scenario_json)?;
    let e = Excitation::from_scenario(&sc).map_err(crate::scenario_err)?;
    let (s, y) = (s.as_slice()?, y.as_slice()?);
    let v = e.initial_vertical_on(rail, s, y);
    Ok(v.into_pyarray(py)
        .reshape(vec![s.len(), y.len()])?
        .into_any())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(initial_depth, m)?)?;
    Ok(())
}

//! Binding of the coupled passage (`railcorr::dynamics::passage`). Conversions only: the run goes with
//! the GIL released; the progress callback reacquires it briefly every `progress_every` steps.

use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use railcorr::dynamics::passage::{record, Passage, PassageOptions, OUTPUTS};
use railcorr::geometry::contact_geometry::TableOptions;

/// The declaration of the passage's outputs: a list of dicts (name, unit, dims, description),
/// in row order; `dims` lists the dimension names after `time`.
#[pyfunction]
fn passage_outputs(py: Python<'_>) -> PyResult<Bound<'_, PyList>> {
    let l = PyList::empty(py);
    for o in OUTPUTS {
        let d = PyDict::new(py);
        d.set_item("name", o.name)?;
        d.set_item("unit", o.unit)?;
        d.set_item("dims", o.dims.names().to_vec())?;
        d.set_item("description", o.description)?;
        l.append(d)?;
    }
    Ok(l)
}

/// Runs one passage of a scenario (JSON text). Returns a dict: `time`, `distance` (samples,),
/// one array per output of `passage_outputs()` shaped (samples, *dims), and the run's `steps`,
/// `shifts`, `seconds`, `omega_dt`, `stability_limit`, `static_loads`, `wear_zone`,
/// `interrupted`, the filter's `filter_bandwidth`, `filter_delay`, `filter_lengths`,
/// `filter_decimation` and `start_state`. `progress(fraction, s_bogie) -> bool|None` is called
/// every `progress_every` steps; returning False stops the run (what was recorded is
/// returned). Options left `None` take the engine's defaults.
#[pyfunction]
#[pyo3(signature = (scenario_json, start=None, end=None, shift_lead=None, table=None, progress=None, progress_every=None))]
#[allow(clippy::too_many_arguments)]
fn run_passage<'py>(
    py: Python<'py>,
    scenario_json: &str,
    start: Option<f64>,
    end: Option<f64>,
    shift_lead: Option<f64>,
    table: Option<(f64, usize, f64, usize)>,
    progress: Option<Py<PyAny>>,
    progress_every: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let sc = crate::parse_scenario(scenario_json)?;
    let d = PassageOptions::default();
    let opts = PassageOptions {
        start,
        end,
        shift_lead: shift_lead.unwrap_or(d.shift_lead),
        table: table.map_or(d.table, |(y_max, ny, yaw_max, npsi)| TableOptions {
            y_max,
            ny,
            yaw_max,
            npsi,
        }),
        progress_every: progress_every.unwrap_or(d.progress_every),
    };
    let result = py.detach(|| {
        let mut p = Passage::new(&sc, opts)?;
        let mut cb = progress_callback(&progress);
        p.run(&mut cb)
    });
    let rec = result.map_err(crate::engine_err)?;
    record_dict(py, &rec)
}

/// The dict of a passage record (the keys of `run_passage`).
pub(crate) fn record_dict<'py>(
    py: Python<'py>,
    rec: &railcorr::dynamics::passage::PassageRecord,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = rec.samples();
    let width = record::row_width();
    d.set_item("time", rec.time.clone().into_pyarray(py))?;
    d.set_item("distance", rec.distance.clone().into_pyarray(py))?;
    for (o, col) in OUTPUTS.iter().zip(record::offsets()) {
        let w = o.dims.width();
        let mut v = Vec::with_capacity(n * w);
        for s in 0..n {
            v.extend_from_slice(&rec.data[s * width + col..s * width + col + w]);
        }
        let a = v.into_pyarray(py);
        let shape: Vec<usize> = match o.dims.names().len() {
            0 => vec![n],
            1 => vec![n, w],
            _ => vec![n, 4, 2],
        };
        d.set_item(o.name, a.reshape(shape)?)?;
    }
    d.set_item("steps", rec.steps)?;
    d.set_item("shifts", rec.shifts)?;
    d.set_item("seconds", rec.seconds)?;
    d.set_item("start_seconds", rec.start_seconds)?;
    d.set_item("omega_dt", rec.omega_dt)?;
    d.set_item("stability_limit", rec.stability_limit)?;
    d.set_item("static_loads", rec.static_loads.to_vec())?;
    d.set_item("wear_zone", rec.wear_zone.to_vec())?;
    d.set_item("interrupted", rec.interrupted)?;
    d.set_item("filter_bandwidth", rec.filter_bandwidth)?;
    d.set_item("filter_delay", rec.filter_delay)?;
    d.set_item("filter_lengths", rec.filter_lengths.to_vec())?;
    d.set_item("filter_decimation", rec.filter_decimation)?;
    d.set_item("start_state", rec.start_state.clone())?;
    d.set_item("creep_model", rec.creep_model.clone())?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run_passage, m)?)?;
    m.add_function(wrap_pyfunction!(passage_outputs, m)?)?;
    Ok(())
}

/// The engine's progress callback from an optional Python `progress(fraction, s_bogie) ->
/// bool|None`: reacquires the GIL, stops (false) on a pending signal, a False return or an
/// exception; None keeps going.
pub(crate) fn progress_callback(progress: &Option<Py<PyAny>>) -> impl FnMut(f64, f64) -> bool + '_ {
    move |frac: f64, s: f64| -> bool {
        match progress {
            None => true,
            Some(f) => Python::attach(|py| {
                if py.check_signals().is_err() {
                    return false;
                }
                match f.call1(py, (frac, s)) {
                    Ok(r) => r.extract::<Option<bool>>(py).ok().flatten().unwrap_or(true),
                    Err(_) => false,
                }
            }),
        }
    }
}

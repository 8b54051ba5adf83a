//! Binding of the profiles, the wheelset contact geometry and the Shen–Hedrick–Elkins creep
//! forces. Conversions only.

use numpy::{IntoPyArray, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use railcorr::creep::{table as creep_table, CreepForceLaw, CreepModel, CreepPatch};
use railcorr::geometry::contact_geometry::{
    ContactPoint, ContactTable, WheelsetContact, WheelsetGeometry,
};
use railcorr::geometry::profiles::{Profile, ProfileKind};

fn kind_of(kind: &str) -> PyResult<ProfileKind> {
    match kind {
        "wheel" => Ok(ProfileKind::Wheel),
        "rail" => Ok(ProfileKind::Rail),
        _ => Err(crate::engine_err(format!(
            "kind = \"{kind}\": must be \"wheel\" or \"rail\""
        ))),
    }
}

/// A profile's points (m) and spline values at `at` (m, or the points if empty): dict.
#[pyfunction]
fn geometry_profile<'py>(
    py: Python<'py>,
    name_or_path: &str,
    kind: &str,
    at: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = Profile::load(name_or_path, kind_of(kind)?).map_err(crate::engine_err)?;
    let (y, z) = p.points();
    let at = at.as_slice()?;
    let ys: Vec<f64> = if at.is_empty() {
        y.to_vec()
    } else {
        at.to_vec()
    };
    let evals: Vec<_> = ys.iter().map(|&v| p.at_y(v)).collect();
    let d = PyDict::new(py);
    d.set_item("name", p.name.clone())?;
    d.set_item("source", p.source.clone())?;
    d.set_item("flange_back_y", p.flange_back_y)?;
    d.set_item("built_in_inclination", p.built_in_inclination)?;
    d.set_item("y", y.to_vec().into_pyarray(py))?;
    d.set_item("z", z.to_vec().into_pyarray(py))?;
    d.set_item("at", ys.clone().into_pyarray(py))?;
    d.set_item(
        "z_at",
        evals
            .iter()
            .map(|e| e.map_or(f64::NAN, |q| q.z))
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "slope_at",
        evals
            .iter()
            .map(|e| e.map_or(f64::NAN, |q| q.slope))
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "curvature_at",
        evals
            .iter()
            .map(|e| e.map_or(f64::NAN, |q| q.curvature))
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

const POINT_NAMES: [&str; 15] = [
    "gap",
    "wheel_y",
    "rail_y",
    "track_y",
    "track_z",
    "x",
    "rolling_radius",
    "contact_angle",
    "curv_wheel_x",
    "curv_wheel_y",
    "curv_rail_y",
    "a_unit",
    "b_unit",
    "hertz_constant",
    "kalker",
];

fn point_values(p: &ContactPoint) -> [f64; 18] {
    let k = p.kalker;
    [
        p.gap,
        p.wheel_y,
        p.rail_y,
        p.track_y,
        p.track_z,
        p.x,
        p.rolling_radius,
        p.contact_angle,
        p.curv_wheel_x,
        p.curv_wheel_y,
        p.curv_rail_y,
        p.a_unit,
        p.b_unit,
        p.hertz_constant,
        k[0],
        k[1],
        k[2],
        k[3],
    ]
}

/// Packs results: per position scalars and (n, wheel 2 [left, right], point 2 [tread, flange]) arrays.
fn pack<'py>(
    py: Python<'py>,
    res: &[WheelsetContact],
    geo: &WheelsetGeometry,
) -> PyResult<Bound<'py, PyDict>> {
    let n = res.len();
    let d = PyDict::new(py);
    d.set_item(
        "lateral_shift",
        res.iter()
            .map(|c| c.lateral_shift)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "yaw",
        res.iter()
            .map(|c| c.yaw)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "roll",
        res.iter()
            .map(|c| c.roll)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "vertical",
        res.iter()
            .map(|c| c.vertical)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    let mut all = vec![[0.0; 18]; n * 4];
    for (i, c) in res.iter().enumerate() {
        for (k, p) in [
            &c.left.tread,
            &c.left.flange,
            &c.right.tread,
            &c.right.flange,
        ]
        .iter()
        .enumerate()
        {
            all[i * 4 + k] = point_values(p);
        }
    }
    for (f, name) in POINT_NAMES.iter().enumerate().take(14) {
        let v: Vec<f64> = all.iter().map(|a| a[f]).collect();
        d.set_item(*name, v.into_pyarray(py).reshape([n, 2, 2])?)?;
    }
    let k: Vec<f64> = all
        .iter()
        .flat_map(|a| [a[14], a[15], a[16], a[17]])
        .collect();
    d.set_item("kalker", k.into_pyarray(py).reshape([n, 2, 2, 4])?)?;
    d.set_item("rail_origin_y", geo.rail_origin_y)?;
    d.set_item("wheel_origin_u", geo.wheel_origin_u)?;
    d.set_item("flange_zone_y", geo.flange_zone_y)?;
    d.set_item("wheel_source", geo.wheel_profile().source.clone())?;
    d.set_item("rail_source", geo.rail_profile().source.clone())?;
    d.set_item("wheel_name", geo.wheel_profile().name.clone())?;
    d.set_item("rail_name", geo.rail_profile().name.clone())?;
    Ok(d)
}

fn geometry_of(scenario_json: &str) -> PyResult<WheelsetGeometry> {
    let sc = crate::parse_scenario(scenario_json)?;
    WheelsetGeometry::from_scenario(&sc).map_err(crate::engine_err)
}

/// Contact geometry at lateral shifts `ys` (m) and yaws `yaws` (rad, same length): rigid
/// contact (roll and vertical solved) when `rolls` is empty, else the imposed rolls (rad) with
/// the vertical position closing the smaller gap.
#[pyfunction]
fn geometry_wheelset_contact<'py>(
    py: Python<'py>,
    scenario_json: &str,
    ys: PyReadonlyArray1<'py, f64>,
    yaws: PyReadonlyArray1<'py, f64>,
    rolls: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry_of(scenario_json)?;
    let (ys, yaws, rolls) = (
        ys.as_slice()?.to_vec(),
        yaws.as_slice()?.to_vec(),
        rolls.as_slice()?.to_vec(),
    );
    if yaws.len() != ys.len() || !(rolls.is_empty() || rolls.len() == ys.len()) {
        return Err(crate::engine_err(
            "lateral shifts, yaws and rolls must have the same length",
        ));
    }
    let res: Result<Vec<WheelsetContact>, _> = py.detach(|| {
        (0..ys.len())
            .map(|i| {
                if rolls.is_empty() {
                    geo.solve(ys[i], yaws[i])
                } else {
                    Ok(geo.contact_with_roll(ys[i], rolls[i], yaws[i]))
                }
            })
            .collect()
    });
    pack(py, &res.map_err(crate::engine_err)?, &geo)
}

/// Builds the contact table (y in +-y_max with ny points, yaw in +-yaw_max with npsi points)
/// and looks it up at (ys, yaws): dict as `geometry_wheelset_contact`, plus "build_seconds".
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn geometry_table_lookup<'py>(
    py: Python<'py>,
    scenario_json: &str,
    y_max: f64,
    ny: usize,
    yaw_max: f64,
    npsi: usize,
    ys: PyReadonlyArray1<'py, f64>,
    yaws: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let geo = geometry_of(scenario_json)?;
    let (ys, yaws) = (ys.as_slice()?.to_vec(), yaws.as_slice()?.to_vec());
    if yaws.len() != ys.len() {
        return Err(crate::engine_err(
            "lateral shifts and yaws must have the same length",
        ));
    }
    let t0 = std::time::Instant::now();
    let table = py
        .detach(|| ContactTable::new(&geo, y_max, ny, yaw_max, npsi))
        .map_err(crate::engine_err)?;
    let build = t0.elapsed().as_secs_f64();
    let mut res = vec![WheelsetContact::default(); ys.len()];
    for (i, r) in res.iter_mut().enumerate() {
        table.lookup(ys[i], yaws[i], r);
    }
    let d = pack(py, &res, &geo)?;
    d.set_item("build_seconds", build)?;
    Ok(d)
}

/// Lateral shift (m) at which the flange zone of the wheel on `side` (+1 right, -1 left)
/// first touches, at zero yaw.
#[pyfunction]
fn geometry_flange_contact_onset(py: Python<'_>, scenario_json: &str, side: f64) -> PyResult<f64> {
    let geo = geometry_of(scenario_json)?;
    py.detach(|| geo.flange_contact_onset(side))
        .map_err(crate::engine_err)
}

/// Equivalent conicity (-) at the lateral amplitude `amplitude` (m), EN 15302 Annex B.
#[pyfunction]
fn geometry_equivalent_conicity(
    py: Python<'_>,
    scenario_json: &str,
    amplitude: f64,
) -> PyResult<f64> {
    let geo = geometry_of(scenario_json)?;
    py.detach(|| geo.equivalent_conicity(amplitude))
        .map_err(crate::engine_err)
}

/// Shen–Hedrick–Elkins creep forces on the wheel: (fx N, fy N, mz N m, saturation).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn creep_forces_she(
    xi: f64,
    eta: f64,
    phi: f64,
    normal_load: f64,
    a: f64,
    b: f64,
    shear_modulus: f64,
    poisson: f64,
    friction: f64,
) -> PyResult<(f64, f64, f64, f64)> {
    let she = PyCreepModel {
        inner: CreepModel::ShenHedrickElkins,
    };
    she.forces(
        xi,
        eta,
        phi,
        normal_load,
        a,
        b,
        shear_modulus,
        poisson,
        friction,
    )
}

/// A tangential-force model of the dynamics (`contact.creep_model`), built once: "kalker-table"
/// loads (or builds and caches) the table for `poisson`.
#[pyclass(name = "CreepModel", module = "railcorr._core", frozen)]
struct PyCreepModel {
    inner: CreepModel,
}

#[pymethods]
impl PyCreepModel {
    #[new]
    fn new(py: Python<'_>, name: &str, poisson: f64) -> PyResult<Self> {
        let inner = py
            .detach(|| CreepModel::from_name(name, poisson))
            .map_err(crate::engine_err)?;
        Ok(PyCreepModel { inner })
    }

    /// The model's one-line description (for the table: where it came from, build time).
    fn describe(&self) -> String {
        self.inner.describe()
    }

    /// Forces on the wheel: (fx N, fy N, mz N m, saturation).
    #[pyo3(signature = (xi, eta, phi, normal_load, a, b, shear_modulus, poisson, friction))]
    #[allow(clippy::too_many_arguments)]
    fn forces(
        &self,
        xi: f64,
        eta: f64,
        phi: f64,
        normal_load: f64,
        a: f64,
        b: f64,
        shear_modulus: f64,
        poisson: f64,
        friction: f64,
    ) -> PyResult<(f64, f64, f64, f64)> {
        let p = CreepPatch::checked(
            [xi, eta, phi],
            normal_load,
            [a, b],
            shear_modulus,
            poisson,
            friction,
        )
        .map_err(crate::engine_err)?;
        let f = self.inner.forces(&p);
        Ok((f.fx, f.fy, f.mz, f.saturation))
    }
}

/// Kalker's exact theory at one Hertzian patch as the table computes its nodes (two steady
/// solves with `resolution` = (n1, n2) elements across the ellipse, Richardson-extrapolated):
/// (fx N, fy N, mz N m).
#[pyfunction]
#[pyo3(signature = (xi, eta, phi, normal_load, a, b, shear_modulus, poisson, friction, resolution=(10, 20)))]
#[allow(clippy::too_many_arguments)]
fn creep_forces_exact(
    py: Python<'_>,
    xi: f64,
    eta: f64,
    phi: f64,
    normal_load: f64,
    a: f64,
    b: f64,
    shear_modulus: f64,
    poisson: f64,
    friction: f64,
    resolution: (usize, usize),
) -> PyResult<(f64, f64, f64)> {
    let spec = creep_table::TableSpec {
        resolution,
        ..creep_table::TableSpec::standard(poisson)
    };
    let patch = creep_table::Patch {
        a,
        b,
        normal_load,
        shear_modulus,
        friction,
    };
    let f = py
        .detach(|| creep_table::exact_forces(&spec, patch, [xi, eta, phi]))
        .map_err(crate::engine_err)?;
    Ok((f[0], f[1], f[2]))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCreepModel>()?;
    m.add_function(wrap_pyfunction!(creep_forces_exact, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_profile, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_wheelset_contact, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_table_lookup, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_flange_contact_onset, m)?)?;
    m.add_function(wrap_pyfunction!(geometry_equivalent_conicity, m)?)?;
    m.add_function(wrap_pyfunction!(creep_forces_she, m)?)?;
    Ok(())
}

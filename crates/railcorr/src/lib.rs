//! railcorr engine: the 3-D train–track model for the study of rail corrugation of Jin et al.
//! (the paper in `shared/spec`), in pure Rust. One module per part of the model; SI units
//! throughout. The Python package `railcorr` drives it through the binding crate.

pub mod alignment;
pub mod antialias;
pub mod contact_geometry;
pub mod coupled;
pub mod creep_forces;
pub mod creep_table;
pub mod curving;
pub mod error;
pub mod evolution;
pub mod excitation;
pub mod hertz;
pub mod integrator;
pub mod passage;
pub mod patch_gap;
pub mod profile_arcs;
pub mod profiles;
pub mod rail_surface;
pub mod receptance;
pub mod rolling_contact;
pub mod scenario;
pub mod track;
pub mod vehicle;
pub mod wear_zone;

pub use scenario::schema::ScenarioError;
pub use scenario::Scenario;

/// faer's dense factorisations split their work by the number of threads, which changes the
/// rounding of the result: the engine runs them sequentially (they are small and done once per
/// run or per frequency), and takes its parallelism at a higher level (frequencies, table
/// points), where each result is computed whole by one thread — so that a scenario gives
/// bitwise the same numbers on any thread count.
pub fn deterministic_linear_algebra() {
    faer::set_global_parallelism(faer::Par::Seq);
}

/// The engine's version, written into every result file.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

//! railcorr engine: the 3-D train–track model for the study of rail corrugation of Jin et al.
//! in pure Rust, SI units throughout. The Python package `railcorr` drives it through the
//! binding crate. One folder per part of the model (docs/architecture.md draws how the data
//! flows through them); a part uses only the parts listed before it here, which
//! `tests/module_cycles.rs` checks:
//!
//! - [`error`], [`scenario`]: the input errors, and the one schema of every parameter;
//! - [`rolling_contact`]: Hertz's closed form and Kalker's non-Hertzian rolling contact;
//! - [`geometry`]: wheel and rail profiles, the contact geometry of a wheelset on its rails;
//! - [`track`]: the alignment of the curve, the modal rails on sleepers and ballast, the
//!   receptance, the moving track window;
//! - [`surface`]: the rail running surface, its initial irregularities and accumulated wear;
//! - [`vehicle`]: the half passenger car;
//! - [`creep`]: the creep forces of a contact patch (Shen–Hedrick–Elkins, FASTSIM, the exact
//!   table);
//! - [`dynamics`]: the coupled vehicle–track system, its time integration and recording, one
//!   passage;
//! - [`wear`]: the non-Hertzian gap of a patch, the wear zone's transient contact and wear,
//!   the evolution over passages.

pub mod error;
pub mod scenario;

pub mod rolling_contact;

pub mod geometry;
pub mod track;

pub mod surface;
pub mod vehicle;

pub mod creep;

pub mod dynamics;

pub mod wear;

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

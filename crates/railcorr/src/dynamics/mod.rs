//! The coupled vehicle–track dynamics (paper Section 2.3): the half car on the modal track
//! window joined at each contact patch, integrated in time by Zhai's explicit method, started
//! from the quasi-static curving equilibrium, recorded without aliasing — one passage over the
//! curve.

pub mod antialias;
pub mod coupled;
pub mod curving;
pub mod integrator;
pub mod passage;

crate::error::input_error!(
    /// A passage that cannot be set up or that failed on the way.
    PassageError
);

impl From<crate::ScenarioError> for PassageError {
    fn from(e: crate::ScenarioError) -> Self {
        PassageError { message: e.message }
    }
}

impl From<crate::creep::CreepForceError> for PassageError {
    fn from(e: crate::creep::CreepForceError) -> Self {
        PassageError { message: e.message }
    }
}

impl From<crate::geometry::contact_geometry::GeometryError> for PassageError {
    fn from(e: crate::geometry::contact_geometry::GeometryError) -> Self {
        PassageError { message: e.message }
    }
}

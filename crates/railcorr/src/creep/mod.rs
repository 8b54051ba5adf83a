//! The creep forces of one contact patch in the dynamics (paper Section 2.2.2, Eq. 20): from
//! the patch's normal load, Hertz ellipse, creepages, materials and friction ([`CreepPatch`]),
//! the longitudinal and lateral creep forces and the spin moment ([`CreepForces`]), by one of
//! the laws behind [`CreepForceLaw`]: Shen–Hedrick–Elkins (the paper's), Kalker's FASTSIM, or a
//! table of the exact theory made by railcorr's own non-Hertzian solver; [`CreepModel`] is the
//! one a scenario chooses.

pub mod fastsim;
pub mod model;
pub mod patch;
pub mod she;
pub mod table;

pub use model::CreepModel;
pub use patch::{CreepForceError, CreepForceLaw, CreepForces, CreepPatch};

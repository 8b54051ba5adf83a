//! The rail running surface that the dynamics (Eq. 19), the non-Hertzian gap (Eq. 22) and the
//! wear all read: each rail's initial irregularity — dents, the cosine corrugation of Eq. 29,
//! the two-dimensional corrugation of Eq. 30, measured or spectral roughness — and the wear the
//! passages have accumulated on a grid along and across the head.

pub mod excitation;
pub mod rail_surface;

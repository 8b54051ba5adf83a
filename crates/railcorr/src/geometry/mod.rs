//! The geometry of wheel and rail (paper Section 2.2.1): the profiles of wheel and rail
//! (measured point files or arc definitions), and the contact geometry of a wheelset on its two
//! rails — contact points, rolling radii, contact angles, curvatures and Hertz constants of each
//! patch (tread and flange) against the lateral shift and yaw of the wheelset.

pub mod builtin;
pub mod contact_geometry;
pub mod profile_arcs;
pub mod profiles;

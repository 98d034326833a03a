//! Design studies: the points of the parameter space a study evaluates.
//!
//! [`sampling`] places the points on the unit cube `[0, 1]^d`; a study maps
//! each coordinate onto its parameter's range and sets the value through
//! [`crate::vehicle::VehicleDocument::with_values`]. [`sensitivity`] says
//! how much each parameter moves an output over those points.

pub mod sampling;
pub mod sensitivity;

//! The trackride vehicle as an FMI 3.0 co-simulation FMU.
//!
//! Built as a shared library (`cdylib`), this crate is the FMU's binary:
//! [`api`] exports the FMI 3.0 C functions over the engine's
//! [`trackride::sim::stepper::Stepper`]. At instantiation it reads the
//! vehicle file and the export settings from the FMU's `resources/`
//! folder ([`config::VEHICLE_FILE`], [`config::CONFIG_FILE`]) and checks the
//! instantiation token against them. As a Rust library it gives
//! `trackride export fmu` the same model, variables and
//! `modelDescription.xml` ([`ExportedModel`]), so the description and the
//! binary cannot disagree.
//!
//! Inputs per station (held over each communication step): road height
//! `road_<st>` (m) and rate `road_vel_<st>` (m/s), and `force_<st>` (N), a
//! force added in the suspension unit, compression positive, the hook for
//! an external semi-active or active suspension controller. Outputs: the
//! channels chosen at export, in SI units.

pub mod api;
pub mod config;
pub mod description;
pub mod instance;
pub mod layout;
pub mod model;

pub use config::{FmuConfig, SolverName};
pub use model::{ExportedModel, FmuError, binary_path_in_archive, built_library_name, fnv1a64_hex};

//! The integration tests of this crate, one module per former test file,
//! built as one test binary: one compile and one link instead of one per
//! file (the suites share the engine and their helpers).

mod common;

mod analytic;
mod bounded_work;
mod calibrate;
mod canonical;
mod comfort_reference;
mod design_study;
mod dsp_reference;
mod exact_solver;
mod frf;
mod hydropneumatic;
mod invariants;
mod large_vehicle;
mod measured;
mod measured_hardening;
mod mutation;
mod optimize;
mod outputs;
mod physical;
mod reference_fixture;
mod ride_limit;
mod sensitivity;
mod simulator;
mod solvers;
mod state_space;
mod stepper;
mod streaming;
mod study;
mod validation;
mod wheelbase_delay;

//! The integration tests of this crate, one module per former test file,
//! built as one test binary: one compile and one link instead of one per
//! file (the suites share the engine and their helpers).

mod common;

mod bounded_work_cli;
mod budget_cli;
mod calibrate_cli;
mod cli;
mod comfort_cli;
mod compare_cli;
mod hardening_cli;
mod measured_cli;
mod modal_json;
mod physical_cli;
mod readme_examples;
mod report;
mod ride_limit_cli;
mod simulate_cli;
mod study_cli;
mod study_page;

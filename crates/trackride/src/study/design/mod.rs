//! Design studies: many variants of one vehicle, each evaluated on the same
//! objectives and constraints.
//!
//! - [`spec`]: the study file (vehicle, parameters, sampling, objectives,
//!   constraints), validated with errors at file, line and field.
//! - [`parameters`]: numeric fields of the vehicle file by path, and the
//!   values (range, list or scale) each may take.
//! - [`sampling`]: the points of the unit cube `[0, 1]^d` a plan evaluates
//!   (full factorial, Latin hypercube, scrambled Sobol').
//! - [`optimize`]: searches on the cube (NSGA-II, CMA-ES) and constrained
//!   Pareto sorting.
//! - [`metric`]: the metric menu; [`evaluate`]: the value of every
//!   criterion for one variant, each run shared by the metrics that read it.
//! - [`execute`]: the variants of a plan or search, in parallel, resumable.
//! - [`sensitivity`]: how much each parameter moves an output (Sobol'
//!   indices, rank-regression coefficients); [`results`]: what a finished
//!   study found.
//! - [`source`]: the vehicle a study file names.
//! - [`batch`]: a study in pieces, for a caller that spreads its variants
//!   over processes or machines (a self-contained spec, slices of the
//!   plan, one search generation at a time, the results of every variant).

pub mod batch;
pub mod evaluate;
pub mod execute;
pub mod metric;
pub mod optimize;
pub mod parameters;
pub mod results;
pub mod sampling;
pub mod sensitivity;
pub mod source;
pub mod spec;

//! Criterion benchmark of a modal calibration of the BMP-II.
//!
//! Run with `cargo bench -p trackride --bench calibrate`. Target (2-core
//! machine, issue #12): five modal targets with four parameters under 1 s.
//!
//! Groups:
//! - `calibrate/table4-5-targets-4-parameters`: the whole fit of
//!   `examples/calibrate-table4.toml` (file already read and validated):
//!   wheel rate, pad stiffness and both hull inertias to Table 4's hull
//!   bounce, pitch, roll, seat bounce and wheel L1 bounce frequencies.
//! - `calibrate/load`: reading and validating that file (the vehicle, every
//!   parameter at both bounds, the mode names).

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use trackride::study::calibrate;

fn fit(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/calibrate-table4.toml");
    let spec = calibrate::load(&file).expect("the example file is valid");
    let mut group = c.benchmark_group("calibrate");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("table4-5-targets-4-parameters", |b| {
        b.iter(|| black_box(calibrate::calibrate(&spec).expect("the fit runs")))
    });
    group.bench_function("load", |b| {
        b.iter(|| black_box(calibrate::load(&file).expect("valid")))
    });
    group.finish();
}

criterion_group!(benches, fit);
criterion_main!(benches);

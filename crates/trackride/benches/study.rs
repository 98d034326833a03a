//! Criterion benchmark of a design study of the BMP-II.
//!
//! Run with `cargo bench -p trackride --bench study`. Target (issue #12,
//! 2-core machine): a 1,000-variant Latin-hypercube study with the two
//! objectives of `examples/studies/front-dampers.toml` run linear (ISO 2631
//! a_w at the seat over `iso-d` at 30 km/h and the peak L1 suspension force
//! over `apg-bumps` at 15 km/h, 60 s at 1 kHz each) and the hull-pitch
//! frequency constraint, in at most 15 s.
//!
//! Groups:
//! - `study/lhs-1000/two-linear-objectives`: the whole study, rayon over
//!   the variants on every core (the file's example with `samples = 1000`).
//! - `study/one-variant`: one variant's two runs and modal analysis, to see
//!   what a variant costs on one core.

use std::collections::HashMap;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use trackride::study::design::evaluate::Evaluator;
use trackride::study::design::execute::{self, Execution};
use trackride::study::design::spec::StudySpec;

const EXAMPLE: &str = include_str!("../../../examples/studies/front-dampers.toml");

fn study(c: &mut Criterion) {
    let text = EXAMPLE.replace("samples = 200", "samples = 1000");
    let spec = StudySpec::from_toml_str(&text, "front-dampers.toml", Path::new(".")).expect("spec");
    assert_eq!(spec.variant_count(), 1000);
    let evaluator = Evaluator::new(&spec).expect("evaluator");
    let jobs = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut group = c.benchmark_group("study");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(60));
    group.bench_function("lhs-1000/two-linear-objectives", |b| {
        b.iter(|| {
            let exec = Execution {
                jobs,
                done: HashMap::new(),
                on_variant: &|_| {},
            };
            let out = execute::run(&spec, &evaluator, &exec).expect("study runs");
            assert!(out.iter().all(|v| v.outcome.is_ok()));
            black_box(out)
        })
    });
    group.measurement_time(Duration::from_secs(10));
    group.bench_function("one-variant", |b| {
        b.iter(|| black_box(evaluator.evaluate(&[6500.0, 1.1]).expect("variant")))
    });
    group.finish();
}

criterion_group!(benches, study);
criterion_main!(benches);

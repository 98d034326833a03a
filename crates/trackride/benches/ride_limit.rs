//! Criterion benchmark of the ride-limiting speed curve on the BMP-II.
//!
//! Run with `cargo bench -p trackride --bench ride_limit`. Target (2-core
//! machine): the full ISO 8608 A–H curve on the defaults (1000 m of road at
//! every speed, 100 Hz output, linear solver, 6 W, search 1–100 km/h) under
//! 5 s.
//!
//! Groups:
//! - `ride-limit/A-H/linear`: one [`study`] call over the eight classes,
//!   rayon over the levels, everything (road generation, simulations,
//!   absorbed power, searches) included.
//! - `ride-limit/one-run/class-F@30kmh`: one absorbed-power evaluation at
//!   the class F limit speed, to see what a single simulation costs.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use trackride::mobility::ride_limit::RideLimitSettings;
use trackride::mobility::{RoughnessLevel, absorbed_power_w, study};
use trackride::{Model, Vehicle};

fn curve(c: &mut Criterion) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let settings = RideLimitSettings::default();
    let levels: Vec<RoughnessLevel> = "ABCDEFGH"
        .chars()
        .map(|k| RoughnessLevel::class(k, &settings.road).expect("class"))
        .collect();
    let mut group = c.benchmark_group("ride-limit");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(20));
    group.bench_function("A-H/linear", |b| {
        b.iter(|| {
            black_box(
                study(&vehicle, &model, &levels, &settings, None, &|_| {}).expect("curve runs"),
            )
        })
    });
    let course = settings.course(&levels[5]);
    group.bench_function("one-run/class-F@30kmh", |b| {
        b.iter(|| {
            black_box(
                absorbed_power_w(&vehicle, &model, &course, 30.0 / 3.6, &settings).expect("run"),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, curve);
criterion_main!(benches);

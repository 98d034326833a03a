//! Criterion benchmarks of the time simulation on the BMP-2.
//!
//! STYLE.md sketches a top-level `benches/` folder; the benchmarks live in the
//! engine crate's own `benches/` instead, so cargo finds them without an extra
//! package and they see only the engine's public API.
//!
//! Run with `cargo bench -p trackride --bench simulate` (a few minutes on two
//! cores). Targets (2-core machine, 60 s of simulated time at a 1 kHz output
//! rate over `apg-bumps`): linear under 10 ms, nonlinear under 100 ms.
//!
//! Groups:
//! - `linear/<course>/60s@1kHz`, `nonlinear/<course>/60s@1kHz`: a whole
//!   [`simulate`] call, setup, recording and dropping the response included.
//! - `linear-reused/apg-bumps/60s@1kHz`: every channel into the previous
//!   run's buffers ([`Simulator::run_into`]), without the page faults of
//!   fresh output memory.
//! - `linear-seat/apg-bumps/60s@1kHz`, `nonlinear-seat/…`: a prepared
//!   [`Simulator`] recording only the seat acceleration, as sweeps use it.
//! - `long-seat/sine-7m/{2000s,8000s}@1kHz`: a prepared linear
//!   [`Simulator`] recording the seat acceleration, far past the course end
//!   (the rear wheel leaves `sine-7m` at 69 s and the motion decays): the
//!   second must take about four times the first, the cost of a run being
//!   linear in its duration (`cargo bench -p trackride --bench simulate --
//!   long-seat`, about a minute).
//! - `setup/*`: the one-off costs inside a run (discretisation, modal
//!   analysis, static equilibrium).
//! - `kernel/linear-step/60000`: the dense step of the linear solver alone, as
//!   many calls as one 60 s run at 1 kHz makes.
//! - `kernel/force-eval/60000`: as many calls of [`ForceModel::eval`] with
//!   every nonlinearity on, over a fixed set of made-up states.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use trackride::sim::{
    ForceModel, Kinematics, LinearDiscretization, NonlinearMethod, NonlinearOptions, Response,
    RoadInput, RunSettings, Simulator, Solver, Tolerances, simulate,
};
use trackride::terrain::Course;
use trackride::{Model, Vehicle, modal, statics};

/// Simulated time of the whole-run benchmarks, s.
const DURATION_S: f64 = 60.0;
/// Output step (and linear solver step), s.
const DT_S: f64 = 1e-3;
/// Vehicle speed, km/h.
const SPEED_KMH: f64 = 15.0;
/// Steps of the kernel benchmark: one 60 s run at 1 kHz.
const KERNEL_STEPS: usize = 60_000;

/// The nonlinear model with every nonlinearity on, solved by `method`
/// (default tolerances for Dormand–Prince).
fn nonlinear_all(method: NonlinearMethod) -> Solver {
    Solver::Nonlinear {
        method,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    }
}

/// One 60 s run of `solver` over the embedded course `course_name`, per
/// iteration, under `<group_name>/<course_name>/60s@1kHz`.
fn bench_run(c: &mut Criterion, group_name: &str, solver: Solver, course_name: &str) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin(course_name).expect("embedded course");
    let settings = RunSettings {
        speed_mps: SPEED_KMH / 3.6,
        duration_s: DURATION_S,
        dt_s: DT_S,
        solver,
    };
    let mut group = c.benchmark_group(group_name);
    // A run takes milliseconds to a fraction of a second: ten samples in a few
    // seconds are enough and keep `cargo bench` to minutes.
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.bench_function(format!("{course_name}/60s@1kHz"), |b| {
        b.iter(|| {
            let response = simulate(
                black_box(&vehicle),
                black_box(&model),
                black_box(&course),
                black_box(&settings),
                &mut |_| {},
            )
            .expect("the BMP-2 runs");
            black_box(response)
        });
    });
    group.finish();
}

fn whole_runs(c: &mut Criterion) {
    for course_name in ["apg-bumps", "sine-7m"] {
        bench_run(c, "linear", Solver::Linear, course_name);
        bench_run(
            c,
            "nonlinear",
            nonlinear_all(NonlinearMethod::Exact),
            course_name,
        );
        bench_run(
            c,
            "dopri5",
            nonlinear_all(NonlinearMethod::Dopri5),
            course_name,
        );
    }
    bench_reused(c);
    bench_seat_only(c, "linear-seat", Solver::Linear);
    bench_seat_only(c, "nonlinear-seat", nonlinear_all(NonlinearMethod::Exact));
    bench_seat_only(c, "dopri5-seat", nonlinear_all(NonlinearMethod::Dopri5));
    bench_long(c);
}

/// Seat-only linear runs of 2,000 s and 8,000 s over `sine-7m` at 1 kHz,
/// under `long-seat/sine-7m/<duration>s@1kHz`: most of either run is the
/// decay after the course, where the state once became subnormal and each
/// step 40 times slower.
fn bench_long(c: &mut Criterion) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").expect("embedded course");
    let speed_mps = SPEED_KMH / 3.6;
    let sim = Simulator::new(
        &vehicle,
        &model,
        DT_S,
        Solver::Linear,
        Some(&["accel_seat"]),
    )
    .expect("the BMP-2 prepares");
    let road = RoadInput::new(&vehicle, &course, speed_mps);
    let mut out = Response::empty();
    let mut group = c.benchmark_group("long-seat");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(10));
    for duration_s in [2000.0, 8000.0] {
        group.bench_function(format!("sine-7m/{duration_s}s@1kHz"), |b| {
            b.iter(|| {
                sim.run_into(
                    black_box(&road),
                    speed_mps,
                    duration_s,
                    &mut out,
                    &mut |_| {},
                )
                .expect("the BMP-2 runs");
                black_box(out.time_s.len())
            });
        });
    }
    group.finish();
}

/// Every channel, 60 s over `apg-bumps`, linear, into the buffers of the
/// previous iteration ([`Simulator::run_into`]): the compute cost without the
/// allocation and first touch of ~45 MB of output, under
/// `linear-reused/apg-bumps/60s@1kHz`.
fn bench_reused(c: &mut Criterion) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("apg-bumps").expect("embedded course");
    let speed_mps = SPEED_KMH / 3.6;
    let sim = Simulator::new(&vehicle, &model, DT_S, Solver::Linear, None).expect("prepares");
    let road = RoadInput::new(&vehicle, &course, speed_mps);
    let mut out = Response::empty();
    let mut group = c.benchmark_group("linear-reused");
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.bench_function("apg-bumps/60s@1kHz", |b| {
        b.iter(|| {
            sim.run_into(
                black_box(&road),
                speed_mps,
                DURATION_S,
                &mut out,
                &mut |_| {},
            )
            .expect("the BMP-2 runs");
            black_box(out.channels.len())
        });
    });
    group.finish();
}

/// A prepared [`Simulator`] recording only the seat acceleration (what a
/// comfort or ride-limit sweep needs), 60 s over `apg-bumps` per iteration,
/// under `<group_name>/apg-bumps/60s@1kHz`. The preparation (statics,
/// discretisation) is outside the loop, as in a sweep.
fn bench_seat_only(c: &mut Criterion, group_name: &str, solver: Solver) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("apg-bumps").expect("embedded course");
    let speed_mps = SPEED_KMH / 3.6;
    let sim = Simulator::new(&vehicle, &model, DT_S, solver, Some(&["accel_seat"]))
        .expect("the BMP-2 prepares");
    let road = RoadInput::new(&vehicle, &course, speed_mps);
    let mut group = c.benchmark_group(group_name);
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(4));
    group.bench_function("apg-bumps/60s@1kHz", |b| {
        b.iter(|| {
            let response = sim
                .run(black_box(&road), speed_mps, DURATION_S, &mut |_| {})
                .expect("the BMP-2 runs");
            black_box(response)
        });
    });
    group.finish();
}

/// The one-off analyses a run starts with.
fn setup_costs(c: &mut Criterion) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let mut group = c.benchmark_group("setup");
    group.bench_function("discretize/1ms", |b| {
        b.iter(|| LinearDiscretization::new(black_box(&model), black_box(DT_S)).expect("expm"));
    });
    group.bench_function("modal-undamped", |b| {
        b.iter(|| modal::undamped(black_box(&model)).expect("modes"));
    });
    group.bench_function("modal-damped", |b| {
        b.iter(|| modal::damped(black_box(&model)).expect("modes"));
    });
    group.bench_function("statics", |b| {
        b.iter(|| statics::solve(black_box(&vehicle), black_box(&model)).expect("equilibrium"));
    });
    group.finish();
}

/// 60 000 calls of the linear step from rest under a constant road input
/// (the model is stable, so the state stays bounded).
fn step_kernel(c: &mut Criterion) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let disc = LinearDiscretization::new(&model, DT_S).expect("expm");
    let n = model.n_dofs();
    let m = model.n_stations();
    let r0 = vec![0.01; m];
    let r1 = vec![0.01; m];
    let mut group = c.benchmark_group("kernel");
    group.sample_size(20);
    group.bench_function(format!("linear-step/{KERNEL_STEPS}"), |b| {
        let mut x = vec![0.0; 2 * n];
        let mut x_next = vec![0.0; 2 * n];
        let mut work = vec![0.0; 2 * n + 2 * m];
        b.iter(|| {
            x.fill(0.0);
            for _ in 0..KERNEL_STEPS {
                disc.step(black_box(&x), &r0, &r1, &mut work, &mut x_next);
                std::mem::swap(&mut x, &mut x_next);
            }
            black_box(x[0])
        });
    });
    group.finish();
}

/// Number of made-up states the force-model benchmark cycles through.
const FORCE_STATES: usize = 64;

/// 60 000 calls of the force model with every nonlinearity on. The states are
/// smooth made-up motions of a few centimetres (and a few tenths of a metre per
/// second) so that dampers change direction, contacts lift and stops engage.
fn force_kernel(c: &mut Criterion) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let statics = statics::solve(&vehicle, &model).expect("equilibrium");
    let fm = ForceModel::new(&model, &statics);
    let n = model.n_dofs();
    let m = model.n_stations();
    let mut states = Vec::with_capacity(FORCE_STATES);
    for k in 0..FORCE_STATES {
        let phase = k as f64 * 0.37;
        let mut q = vec![0.0; n];
        let mut qd = vec![0.0; n];
        let mut r = vec![0.0; m];
        let mut rd = vec![0.0; m];
        for j in 0..n {
            q[j] = 0.05 * (phase + j as f64).sin();
            qd[j] = 0.5 * (phase + 1.3 * j as f64).cos();
        }
        for i in 0..m {
            r[i] = 0.08 * (phase + 0.7 * i as f64).sin().max(0.0);
            rd[i] = 0.6 * (phase + 0.7 * i as f64).cos();
        }
        states.push((q, qd, r, rd));
    }
    // One tension per force element; the model's element count is an upper
    // bound (the force model merges a station's pad and track-tension springs).
    let mut tension = vec![0.0; model.elements.len()];
    let mut qdd = vec![0.0; n];
    let mut group = c.benchmark_group("kernel");
    group.sample_size(20);
    group.bench_function(format!("force-eval/{KERNEL_STEPS}"), |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for k in 0..KERNEL_STEPS {
                let (q, qd, r, rd) = &states[k % FORCE_STATES];
                let s = Kinematics { q, qd, r, rd };
                fm.eval(NonlinearOptions::ALL, black_box(s), &mut tension, &mut qdd);
                sum += qdd[0];
            }
            black_box(sum)
        });
    });
    group.finish();
}

criterion_group!(benches, whole_runs, setup_costs, step_kernel, force_kernel);
criterion_main!(benches);

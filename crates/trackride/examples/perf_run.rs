//! Runs a fixed number of simulations for profiling with `perf stat` or
//! `perf record` (cycle counts are steadier than wall time on a busy machine):
//! `cargo run --release -p trackride --example perf_run -- linear apg-bumps 10`.

use trackride::sim::{NonlinearOptions, RunSettings, Solver, Tolerances, simulate};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let solver = match args.get(1).map(String::as_str).unwrap_or("linear") {
        "nonlinear" => Solver::Nonlinear {
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        },
        _ => Solver::Linear,
    };
    let course_name = args.get(2).map(String::as_str).unwrap_or("apg-bumps");
    let runs: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10);
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::resolve(course_name).expect("course");
    let settings = RunSettings {
        speed_mps: 15.0 / 3.6,
        duration_s: 60.0,
        dt_s: 1e-3,
        solver,
    };
    let start = std::time::Instant::now();
    let mut checksum = 0.0;
    for _ in 0..runs {
        let r = simulate(&vehicle, &model, &course, &settings, &mut |_| {}).expect("run");
        checksum += r.channels[0].data.iter().map(|v| v.abs()).sum::<f64>();
    }
    let per_run = start.elapsed().as_secs_f64() / runs as f64;
    println!(
        "{runs} runs, {:.2} ms per run, checksum {checksum:.6e}",
        per_run * 1e3
    );
}

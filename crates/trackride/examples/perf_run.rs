//! Runs a fixed number of simulations for profiling with `perf stat` or
//! `perf record` (cycle counts are steadier than wall time on a busy machine):
//! `cargo run --release -p trackride --example perf_run -- linear apg-bumps 10`.
//! Solvers: `linear`, `nonlinear` (the exact regime method), `dopri5`; a
//! fourth argument `seat` records the seat acceleration only.

use trackride::sim::{NonlinearMethod, NonlinearOptions, RoadInput, Simulator, Solver, Tolerances};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let nonlinear = |method| Solver::Nonlinear {
        method,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    };
    let solver = match args.get(1).map(String::as_str).unwrap_or("linear") {
        "nonlinear" => nonlinear(NonlinearMethod::Exact),
        "dopri5" => nonlinear(NonlinearMethod::Dopri5),
        _ => Solver::Linear,
    };
    let course_name = args.get(2).map(String::as_str).unwrap_or("apg-bumps");
    let runs: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10);
    let seat = args.get(4).is_some_and(|s| s == "seat");
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::resolve(course_name).expect("course");
    let speed_mps = 15.0 / 3.6;
    let select: Option<&[&str]> = if seat { Some(&["accel_seat"]) } else { None };
    let sim = Simulator::new(&vehicle, &model, 1e-3, solver, select).expect("prepares");
    let road = RoadInput::new(&vehicle, &course, speed_mps);
    let start = std::time::Instant::now();
    let mut checksum = 0.0;
    for _ in 0..runs {
        let r = sim.run(&road, speed_mps, 60.0, &mut |_| {}).expect("run");
        checksum += r.channels[0].data.iter().map(|v| v.abs()).sum::<f64>();
    }
    let per_run = start.elapsed().as_secs_f64() / runs as f64;
    println!(
        "{runs} runs, {:.2} ms per run, checksum {checksum:.6e}",
        per_run * 1e3
    );
}

//! Design studies in the engine: the study file, one variant against the
//! standalone analyses of the same vehicle, and the plan's runs.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;

use trackride::dof::Dof;
use trackride::metrics::Window;
use trackride::sim::{self, RunSettings, Solver};
use trackride::study::course::load_course;
use trackride::study::design::evaluate::Evaluator;
use trackride::study::design::execute::{self, Execution, Variant};
use trackride::study::design::spec::StudySpec;
use trackride::{Model, comfort, modal, units};

const EXAMPLE: &str = include_str!("../../../../examples/studies/front-dampers.toml");

fn spec(text: &str) -> StudySpec {
    StudySpec::from_toml_str(text, "study.toml", Path::new(".")).unwrap()
}

fn small(samples: usize) -> String {
    EXAMPLE
        .replace("samples = 200", &format!("samples = {samples}"))
        .replace("duration_s = 60", "duration_s = 12")
}

#[test]
fn the_example_study_reads_and_counts_its_variants() {
    let s = spec(EXAMPLE);
    assert_eq!(s.name, "front dampers vs wheel rate");
    assert_eq!(s.parameters.len(), 2);
    assert!(
        s.parameters[1].fields.len() >= 3,
        "the glob matches every suspension"
    );
    assert_eq!(s.variant_count(), 200);
    assert_eq!(s.objectives.len(), 2);
    assert_eq!(s.constraints.len(), 1);
    let ev = Evaluator::new(&s).unwrap();
    assert_eq!(ev.runs_per_variant(), 2);
}

/// A variant's values equal the standalone modal analysis and simulation of
/// the same vehicle, computed here through the public engine API.
#[test]
fn a_variant_equals_the_standalone_analyses_of_its_vehicle() {
    let s = spec(&small(4));
    let ev = Evaluator::new(&s).unwrap();
    let x = [6500.0, 1.15];
    let values = ev.evaluate(&x).unwrap();
    let v = ev.document(&x, None).unwrap().vehicle().unwrap();
    let model = Model::from_vehicle(&v);
    // Constraint: hull pitch frequency.
    let modes = modal::undamped(&model).unwrap();
    let pitch = modes
        .iter()
        .max_by(|a, b| {
            a.energy_shares[Dof::HULL_PITCH.index()]
                .total_cmp(&b.energy_shares[Dof::HULL_PITCH.index()])
        })
        .unwrap();
    assert_eq!(values[2], pitch.frequency_hz);
    // Objective 1: a_w at the seat on iso-d at 30 km/h, 12 s, every channel.
    let run = |course: &str, kmh: f64, duration_s: f64| {
        let c = load_course(course).unwrap().course;
        let settings = RunSettings {
            speed_mps: units::kmh_to_mps(kmh),
            duration_s,
            dt_s: 1e-3,
            solver: Solver::Linear,
        };
        sim::simulate(&v, &model, &c, &settings, &mut |_| {}).unwrap()
    };
    let r = run("iso-d", 30.0, 12.0);
    let (i0, i1) = Window::default_for(&r).indices(&r.time_s);
    let wk = comfort::WeightingFilter::new(comfort::Weighting::Wk, 1000.0).unwrap();
    let aw = comfort::metrics::evaluate(&r.channel("accel_seat").unwrap().data, &wk, i0..i1)
        .unwrap()
        .a_w;
    assert!(
        (values[0] - aw).abs() <= 1e-12 * aw,
        "{} vs {aw}",
        values[0]
    );
    // Objective 2: max |susp_force_L1| over apg-bumps at 15 km/h, 60 s.
    let r = run("apg-bumps", 15.0, 60.0);
    let (i0, i1) = Window::default_for(&r).indices(&r.time_s);
    let f = &r.channel("susp_force_L1").unwrap().data[i0..i1];
    let peak = f.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    assert!(
        (values[1] - peak).abs() <= 1e-12 * peak,
        "{} vs {peak}",
        values[1]
    );
    // The variant's parameters are in its vehicle.
    assert_eq!(
        v.stations[0]
            .damper
            .as_ref()
            .unwrap()
            .compression_n_s_per_m
            .value,
        6500.0
    );
}

fn run_with(s: &StudySpec, jobs: usize, done: HashMap<usize, Variant>) -> (Vec<Variant>, usize) {
    let ev = Evaluator::new(s).unwrap();
    let seen = Mutex::new(0usize);
    let on = |_: &Variant| *seen.lock().unwrap() += 1;
    let exec = Execution {
        jobs,
        done,
        on_variant: &on,
    };
    let out = execute::run(s, &ev, &exec).unwrap();
    let n = *seen.lock().unwrap();
    (out, n)
}

#[test]
fn one_and_two_jobs_and_a_resumed_run_give_the_same_variants() {
    let s = spec(&small(6));
    let (one, n1) = run_with(&s, 1, HashMap::new());
    let (two, n2) = run_with(&s, 2, HashMap::new());
    assert_eq!(one, two);
    assert_eq!((n1, n2), (6, 6));
    assert_eq!(
        one.iter().map(|v| v.id).collect::<Vec<_>>(),
        (1..=6).collect::<Vec<_>>()
    );
    // Resume with three finished: only the other three are evaluated.
    let done: HashMap<usize, Variant> = one.iter().take(3).map(|v| (v.id, v.clone())).collect();
    let (resumed, n) = run_with(&s, 2, done);
    assert_eq!(resumed, one);
    assert_eq!(n, 3);
    // A finished variant that is not this plan's is refused.
    let mut wrong = one[0].clone();
    wrong.x[0] += 1.0;
    let ev = Evaluator::new(&s).unwrap();
    let exec = Execution {
        jobs: 1,
        done: HashMap::from([(1, wrong)]),
        on_variant: &|_| {},
    };
    let e = execute::run(&s, &ev, &exec).unwrap_err();
    assert!(e.to_string().contains("variant 1"), "{e}");
}

#[test]
fn a_refused_variant_is_recorded_with_its_error() {
    // A negative wheel rate is refused by the vehicle file's validation.
    let text = small(3)
        .replace("scale = [0.7, 1.3]", "scale = [0.7, 1.3]\n")
        .replace(
            "range = [2000, 9000]",
            "range = [2000, 9000]\n[[parameters]]\npath = \"hull.mass_kg\"\nrange = [-1000, -500]",
        );
    let s = spec(&text);
    let (out, _) = run_with(&s, 2, HashMap::new());
    assert_eq!(out.len(), 3);
    for v in &out {
        let e = v.outcome.as_ref().unwrap_err();
        assert!(e.contains("hull.mass_kg"), "{e}");
    }
}

//! The co-simulation stepper (`sim::stepper`) against `simulate` and the
//! statics: fed the course under each station with the first-order hold of
//! `simulate` (`ṙ_k = (r_{k+1} − r_k) / h`), it gives the same channels; a
//! constant unit force moves the static equilibrium as `K Δq = G f` says.

use trackride::linalg;
use trackride::sim::stepper::{self, Stepper};
use trackride::sim::{self, NonlinearOptions, RoadInput, RunSettings, Solver, Tolerances};
use trackride::terrain::Course;
use trackride::{Model, Vehicle, units};

/// Drive the stepper over `course` for `duration_s` in steps of `dt_s`,
/// the road from the course at the step ends, with the unit forces `f`:
/// every channel at every step end (the first row at t = 0).
fn drive(
    stepper: &mut Stepper,
    vehicle: &Vehicle,
    course: &Course,
    speed_mps: f64,
    duration_s: f64,
    dt_s: f64,
) -> Vec<Vec<f64>> {
    let road = RoadInput::new(vehicle, course, speed_mps);
    let m = stepper.n_stations();
    let n_steps = (duration_s / dt_s).round() as usize;
    let (mut r0, mut rd) = (vec![0.0; m], vec![0.0; m]);
    let (mut r1, mut scratch) = (vec![0.0; m], vec![0.0; m]);
    road.eval(0.0, &mut r0, &mut rd);
    let mut rows = Vec::with_capacity(n_steps + 1);
    let mut out = vec![0.0; stepper.outputs().len()];
    stepper.road_heights_m().copy_from_slice(&r0);
    stepper.outputs_into(&mut out);
    rows.push(out.clone());
    for k in 0..n_steps {
        road.eval((k + 1) as f64 * dt_s, &mut r1, &mut scratch);
        stepper.road_heights_m().copy_from_slice(&r0);
        for i in 0..m {
            stepper.road_velocities_mps()[i] = (r1[i] - r0[i]) / dt_s;
        }
        stepper.advance(dt_s).unwrap();
        stepper.outputs_into(&mut out);
        rows.push(out.clone());
        std::mem::swap(&mut r0, &mut r1);
    }
    rows
}

/// The largest difference between the stepper's channel and `simulate`'s,
/// over the channel's peak-to-peak range, for every channel.
fn worst_difference(
    stepper: &Stepper,
    rows: &[Vec<f64>],
    response: &sim::Response,
) -> Vec<(String, f64)> {
    let mut worst = Vec::new();
    for (c, o) in stepper.outputs().iter().enumerate() {
        let want = &response.channel(&o.name).unwrap().data;
        assert_eq!(want.len(), rows.len(), "{}", o.name);
        let (lo, hi) = want
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        let range = hi - lo;
        assert!(range > 0.0, "{} moves", o.name);
        let mut d: f64 = 0.0;
        for (row, &w) in rows.iter().zip(want) {
            d = d.max((row[c] - w).abs());
        }
        worst.push((o.name.clone(), d / range));
    }
    worst
}

fn channel_names(stepper: &Stepper) -> Vec<String> {
    stepper.outputs().iter().map(|o| o.name.clone()).collect()
}

#[test]
fn the_linear_stepper_reproduces_simulate_on_the_sine_course() {
    let v = Vehicle::bmp2();
    let model = Model::from_vehicle(&v);
    let course = Course::builtin("sine-7m").unwrap();
    let speed = units::kmh_to_mps(15.0);
    let (duration, dt) = (20.0, 1e-3);
    let mut stepper = Stepper::new(&v, &model, Solver::Linear, None).unwrap();
    let names = channel_names(&stepper);
    assert!(names.contains(&"accel_seat".to_string()));
    assert!(names.iter().any(|n| n.starts_with("susp_defl_")));
    assert_eq!(names, stepper::default_channels(&v));
    let rows = drive(&mut stepper, &v, &course, speed, duration, dt);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let settings = RunSettings {
        speed_mps: speed,
        duration_s: duration,
        dt_s: dt,
        solver: Solver::Linear,
    };
    let sim = sim::Simulator::new(&v, &model, dt, Solver::Linear, Some(&refs)).unwrap();
    let road = RoadInput::new(&v, &course, speed);
    let r = sim
        .run(&road, speed, settings.duration_s, &mut |_| {})
        .unwrap();
    for (name, d) in worst_difference(&stepper, &rows, &r) {
        assert!(d < 1e-9, "{name}: {d:e} of its range");
    }
    assert!((stepper.time_s() - duration).abs() < 1e-9);
}

#[test]
fn the_nonlinear_stepper_matches_simulate_within_the_solver_tolerance() {
    let v = Vehicle::bmp2();
    let model = Model::from_vehicle(&v);
    let course = Course::builtin("sine-7m").unwrap();
    let speed = units::kmh_to_mps(15.0);
    let (duration, dt) = (12.0, 1e-3);
    let solver = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    };
    let mut stepper = Stepper::new(&v, &model, solver, None).unwrap();
    let rows = drive(&mut stepper, &v, &course, speed, duration, dt);
    let names = channel_names(&stepper);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let sim = sim::Simulator::new(&v, &model, dt, solver, Some(&refs)).unwrap();
    let road = RoadInput::new(&v, &course, speed);
    let r = sim.run(&road, speed, duration, &mut |_| {}).unwrap();
    for (name, d) in worst_difference(&stepper, &rows, &r) {
        assert!(d < 1e-3, "{name}: {d:e} of its range");
    }
    let stats = stepper.stats();
    assert!(stats.accepted >= 12_000, "{stats:?}");
    // The asymmetric dampers switch on this course: the events were located.
    assert!(stats.events > 0, "{stats:?}");
}

/// `Δq = K⁻¹ G f`: the static displacement under unit forces `f` (N,
/// compression positive), column s of `G` the couplings of station s's
/// suspension unit, and the deflections `−a · Δq` of every unit.
fn static_deflections(model: &Model, f: &[f64]) -> Vec<f64> {
    let n = model.n_dofs();
    let mut g = vec![0.0; n];
    let units: Vec<_> = model
        .elements
        .iter()
        .filter_map(|e| match e {
            trackride::model::Element::Suspension(s) => Some(s),
            _ => None,
        })
        .collect();
    for s in &units {
        for &(j, a) in s.couplings.as_slice() {
            g[j.index()] += a * f[s.station];
        }
    }
    let dq = linalg::solve(&model.K, &g).unwrap();
    let mut defl = vec![0.0; model.n_stations()];
    for s in &units {
        for &(j, a) in s.couplings.as_slice() {
            defl[s.station] -= a * dq[j.index()];
        }
    }
    defl
}

/// The linear stiffness of station `s`'s suspension unit, N/m.
fn unit_stiffness(model: &Model, s: usize) -> f64 {
    model
        .elements
        .iter()
        .find_map(|e| match e {
            trackride::model::Element::Suspension(u) if u.station == s => {
                Some(e.stiffness_n_per_m())
            }
            _ => None,
        })
        .unwrap()
}

/// Run `stepper` with forces `f` and a flat road in long exact steps until
/// it has settled, and return the channels.
fn settle(stepper: &mut Stepper, f: &[f64], h_s: f64, steps: usize) -> Vec<f64> {
    stepper.unit_forces_n().copy_from_slice(f);
    for _ in 0..steps {
        stepper.advance(h_s).unwrap();
    }
    let mut out = vec![0.0; stepper.outputs().len()];
    stepper.outputs_into(&mut out);
    out
}

#[test]
fn a_constant_unit_force_moves_the_static_deflections_as_the_stiffness_matrix_says() {
    let v = Vehicle::bmp2();
    let model = Model::from_vehicle(&v);
    let mut stepper = Stepper::new(&v, &model, Solver::Linear, None).unwrap();
    let names = channel_names(&stepper);
    let m = model.n_stations();
    let station = 2;
    let mut f = vec![0.0; m];
    f[station] = 5_000.0;
    let mut at_rest = vec![0.0; names.len()];
    stepper.outputs_into(&mut at_rest);
    let got = settle(&mut stepper, &f, 0.5, 400);
    let want = static_deflections(&model, &f);
    for (s, st) in v.stations.iter().enumerate() {
        let c = names
            .iter()
            .position(|n| *n == format!("susp_defl_{}", st.name))
            .unwrap();
        assert!(
            (got[c] - want[s]).abs() < 1e-9,
            "{}: {} vs {}",
            st.name,
            got[c],
            want[s]
        );
        // The unit's force, preload included, changes by its spring's
        // k · deflection plus the force added in it.
        let k = unit_stiffness(&model, s);
        let cf = names
            .iter()
            .position(|n| *n == format!("susp_force_{}", st.name))
            .unwrap();
        let df = got[cf] - at_rest[cf];
        assert!(
            (df - (k * got[c] + f[s])).abs() < 1e-6,
            "{}: force change {df} vs {}",
            st.name,
            k * got[c] + f[s]
        );
    }
    // The loaded unit extends (negative compression), less than f / k
    // because the hull rises on the other units too.
    let k = v.stations[station].spring.wheel_rate_n_per_m.value;
    let c = names
        .iter()
        .position(|n| *n == format!("susp_defl_{}", v.stations[station].name))
        .unwrap();
    assert!(got[c] < 0.0 && -got[c] < f[station] / k, "{}", got[c]);
}

#[test]
fn forces_in_proportion_to_the_wheel_rates_shift_every_deflection_by_force_over_rate() {
    // f_s = k_s Δ in every unit: the hull rises by Δ on unchanged wheel
    // loads, so every unit extends by exactly f_s / k_s = Δ.
    let v = Vehicle::bmp2();
    let model = Model::from_vehicle(&v);
    for solver in [
        Solver::Linear,
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            options: NonlinearOptions::ALL,
            tolerances: Tolerances::default(),
        },
    ] {
        let mut stepper = Stepper::new(&v, &model, solver, None).unwrap();
        let names = channel_names(&stepper);
        let delta = 0.02;
        let f: Vec<f64> = v
            .stations
            .iter()
            .map(|s| s.spring.wheel_rate_n_per_m.value * delta)
            .collect();
        let (h, steps) = match solver {
            Solver::Linear => (0.5, 400),
            Solver::Nonlinear { .. } => (0.01, 6000),
        };
        let got = settle(&mut stepper, &f, h, steps);
        for (s, st) in v.stations.iter().enumerate() {
            let c = names
                .iter()
                .position(|n| *n == format!("susp_defl_{}", st.name))
                .unwrap();
            let want = -f[s] / st.spring.wheel_rate_n_per_m.value;
            assert!(
                (got[c] - want).abs() < 1e-6 * delta + 1e-9,
                "{:?} {}: {} vs {want}",
                solver,
                st.name,
                got[c]
            );
        }
    }
}

#[test]
fn the_linear_step_with_forces_agrees_with_the_adaptive_solver_without_nonlinearities() {
    // A force step on one unit and a road ramp, Γ_f (exact) against the
    // Dormand–Prince solver with every nonlinearity off, over 3 s.
    let v = Vehicle::bmp2();
    let model = Model::from_vehicle(&v);
    let tight = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::NONE,
        tolerances: Tolerances {
            rtol: 1e-10,
            atol: 1e-13,
            h_max_s: 1e-3,
        },
    };
    let mut exact = Stepper::new(&v, &model, Solver::Linear, None).unwrap();
    let mut adaptive = Stepper::new(&v, &model, tight, None).unwrap();
    let m = model.n_stations();
    let dt = 0.01;
    let mut a = vec![0.0; exact.outputs().len()];
    let mut b = a.clone();
    let mut worst: f64 = 0.0;
    for k in 0..300 {
        for s in [&mut exact, &mut adaptive] {
            s.unit_forces_n()[0] = if k >= 10 { 3_000.0 } else { 0.0 };
            s.unit_forces_n()[m - 1] = -1_500.0 * (0.05 * k as f64).sin();
            s.road_velocities_mps()[1] = if k < 50 { 0.02 } else { 0.0 };
            s.advance(dt).unwrap();
        }
        exact.outputs_into(&mut a);
        adaptive.outputs_into(&mut b);
        for (x, y) in a.iter().zip(&b) {
            worst = worst.max((x - y).abs() / (1.0 + y.abs()));
        }
    }
    assert!(worst < 1e-6, "{worst:e}");
}

#[test]
fn bad_steps_inputs_and_channels_are_refused() {
    let v = Vehicle::bmp2();
    let model = Model::from_vehicle(&v);
    assert!(Stepper::new(&v, &model, Solver::Linear, Some(&["no_such"])).is_err());
    let bad_tol = Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances {
            rtol: 0.0,
            ..Tolerances::default()
        },
    };
    assert!(Stepper::new(&v, &model, bad_tol, None).is_err());
    let mut s = Stepper::new(&v, &model, Solver::Linear, Some(&["accel_hull_cg"])).unwrap();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e9] {
        assert!(s.advance(h).is_err(), "{h}");
    }
    s.road_heights_m()[0] = f64::NAN;
    assert!(s.advance(1e-3).is_err());
    assert_eq!(s.time_s(), 0.0, "a refused step does not move time");
    s.reset(2.5);
    assert_eq!(s.time_s(), 2.5);
    s.advance(1e-3).unwrap();
    let mut out = [f64::NAN];
    s.outputs_into(&mut out);
    assert_eq!(out[0], 0.0, "at rest on a flat road nothing moves");
}

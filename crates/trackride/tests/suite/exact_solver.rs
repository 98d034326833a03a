//! The exact regime solver (`NonlinearMethod::Exact`, `sim::regime`) against
//! Dormand–Prince 5(4), the reference method: at tight tolerance it is the
//! truth the comparisons measure from; at its default tolerances it is the
//! accuracy the exact solver must at least match, channel by channel.

use crate::common;
use common::spec;

use common::{TIGHT, bmp2_edited, faded_sine, run};
use trackride::sim::{
    NonlinearMethod, NonlinearOptions, Response, Solver, SolverReport, StepStats, Tolerances,
};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

/// Every nonlinearity on, solved by `method` with `tolerances`.
fn solver(method: NonlinearMethod, tolerances: Tolerances) -> Solver {
    Solver::Nonlinear {
        options: NonlinearOptions::ALL,
        tolerances,
        method,
    }
}

fn stats(r: &Response) -> (NonlinearMethod, StepStats) {
    match r.solver {
        SolverReport::Nonlinear { method, stats, .. } => (method, stats),
        SolverReport::Linear { .. } => panic!("a nonlinear run"),
    }
}

/// RMS difference of every channel, by name.
fn rms_differences(a: &Response, b: &Response) -> Vec<(String, f64, f64)> {
    a.channels
        .iter()
        .zip(&b.channels)
        .map(|(x, y)| {
            assert_eq!(x.name, y.name);
            let n = x.data.len() as f64;
            let d = x.data.iter().zip(&y.data).map(|(p, q)| (p - q) * (p - q));
            let scale = y.data.iter().map(|q| q * q).sum::<f64>() / n;
            (x.name.clone(), (d.sum::<f64>() / n).sqrt(), scale.sqrt())
        })
        .collect()
}

/// The accuracy criterion on the BMP-II over the three embedded
/// courses, 60 s at 1 kHz: every channel's RMS difference to Dormand–Prince
/// at rtol 1e-10 is no larger with the exact solver than with
/// Dormand–Prince at its default tolerances. (Measured: at most 3e-3, 8e-4
/// and 1.5e-4 of it over apg-bumps, sine-7m and iso-d; the lift-off flags
/// agree sample for sample.)
#[test]
fn exact_solver_is_at_least_as_accurate_as_dopri5_on_every_channel() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    for name in ["apg-bumps", "sine-7m", "iso-d"] {
        let c = Course::builtin(name).expect("embedded course");
        let go = |s| run(&v, &m, &c, 15.0 / 3.6, 60.0, 1e-3, s);
        let reference = go(solver(NonlinearMethod::Dopri5, TIGHT));
        let dopri = go(solver(NonlinearMethod::Dopri5, Tolerances::default()));
        let exact = go(solver(NonlinearMethod::Exact, Tolerances::default()));
        let (method, st) = stats(&exact);
        assert_eq!(method, NonlinearMethod::Exact, "{name}");
        assert!(st.events > 100, "{name}: force laws switch ({st:?})");
        assert_eq!(st.rejected, 0, "{name}: no piece needs halving");
        let d = rms_differences(&dopri, &reference);
        let e = rms_differences(&exact, &reference);
        for ((channel, err_dopri, scale), (_, err_exact, _)) in d.iter().zip(&e) {
            assert!(
                err_exact <= err_dopri,
                "{name} {channel}: exact {err_exact:.3e}, Dormand–Prince {err_dopri:.3e} (RMS {scale:.3e})"
            );
            assert!(
                *err_exact <= 1e-5 * scale + 1e-12,
                "{name} {channel}: exact {err_exact:.3e} of RMS {scale:.3e}"
            );
        }
    }
}

/// A vehicle of `per_side` stations a side over 3.2 m (no travel stops:
/// the spec vehicles have none), asymmetric dampers at every other station,
/// track tension `track` ([`spec::row_vehicle`]).
fn vehicle(per_side: usize, track: spec::Track) -> Vehicle {
    let spacing = 3.2 / (per_side - 1) as f64;
    spec::row_vehicle(per_side, (1.6, spacing), 250.0, (7_000.0, 1_500.0), track)
}

/// Two, five and seven stations a side (state sizes 16, 28 and 36), belt
/// and parallel track tension, over a sine steep enough to lift wheels: the
/// exact solver's RMS difference to Dormand–Prince at rtol 1e-10 is within
/// 1e-6 of each channel's RMS, and no larger than Dormand–Prince's at its
/// default tolerances, while the dampers switch and wheels lift.
#[test]
fn exact_solver_matches_the_reference_for_other_sizes_and_track_models() {
    let c = faded_sine(40.0, 2.0, 1.2, 0.12, 2.4);
    for (per_side, track) in [
        (2, spec::Track::Parallel(60_000.0)),
        (5, spec::Track::Belt(40_000.0, 2.2, -2.2)),
        (7, spec::Track::Parallel(60_000.0)),
        (7, spec::Track::Belt(40_000.0, 2.2, -2.2)),
    ] {
        let v = vehicle(per_side, track.clone());
        let m = Model::from_vehicle(&v);
        let go = |s| run(&v, &m, &c, 6.0, 6.0, 1e-3, s);
        let reference = go(solver(NonlinearMethod::Dopri5, TIGHT));
        let dopri = go(solver(NonlinearMethod::Dopri5, Tolerances::default()));
        let exact = go(solver(NonlinearMethod::Exact, Tolerances::default()));
        let (method, st) = stats(&exact);
        assert_eq!(method, NonlinearMethod::Exact);
        assert!(st.events > 10, "{per_side} a side, {track:?}: {st:?}");
        let lifted: f64 = exact
            .channels
            .iter()
            .filter(|ch| ch.name.starts_with("lift_off_"))
            .map(|ch| ch.data.iter().sum::<f64>())
            .sum();
        assert!(lifted > 0.0, "{per_side} a side: some wheel lifts");
        let d = rms_differences(&dopri, &reference);
        for ((channel, err, scale), (_, err_dopri, _)) in
            rms_differences(&exact, &reference).into_iter().zip(&d)
        {
            assert!(
                err <= 1e-6 * scale + 1e-12 && err <= *err_dopri,
                "{per_side} a side, {track:?}, {channel}: {err:.3e} of RMS {scale:.3e} \
                 (Dormand–Prince {err_dopri:.3e})"
            );
        }
    }
}

/// A spring curve that is not affine (the hydropneumatic unit) has no regime
/// form: the exact method falls back to Dormand–Prince, and says so.
#[test]
fn a_nonlinear_spring_curve_falls_back_to_dopri5() {
    let v = Vehicle::from_toml_str(
        include_str!("../../../../vehicles/bmp2-hydropneumatic.toml"),
        "hydro.toml",
    )
    .expect("the hydropneumatic BMP-II loads");
    let c = faded_sine(20.0, 2.0, 7.0, 0.05, 7.0);
    let method_run = |v: &Vehicle| {
        let m = Model::from_vehicle(v);
        let exact = solver(NonlinearMethod::Exact, Tolerances::default());
        stats(&run(v, &m, &c, 4.0, 3.0, 1e-3, exact)).0
    };
    assert_eq!(method_run(&v), NonlinearMethod::Dopri5);
    // Every law affine again (the spring linear): the exact method runs.
    assert_eq!(method_run(&bmp2_edited(&[])), NonlinearMethod::Exact);
}

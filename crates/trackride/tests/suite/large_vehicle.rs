//! A vehicle of 50 stations a side (104 DOF): modal analysis with finite
//! energy shares and sensible names (issue #10 §2).

use crate::common;
use common::spec;

use trackride::model::Dof;
use trackride::{Model, Vehicle, modal};

/// 50 identical stations a side, 0.1 m apart: clusters of dozens of equal
/// wheel-hop eigenvalues.
pub fn fifty_a_side() -> Vehicle {
    spec::stations_a_side(50, (30_000.0, 150_000.0, 30_000.0), (90.0, 17_500.0, 636.0))
}

/// Shares of every mode finite, in [0, 1] and summing to 1; the named share
/// finite and positive.
fn check_shares(what: &str, k: usize, shares: &[f64], named: f64) {
    assert!(
        shares
            .iter()
            .all(|s| s.is_finite() && (0.0..=1.0 + 1e-12).contains(s)),
        "{what} mode {k}: shares {shares:?}"
    );
    let sum: f64 = shares.iter().sum();
    assert!(
        (sum - 1.0).abs() < 1e-9,
        "{what} mode {k}: shares sum to {sum}"
    );
    assert!(
        named.is_finite() && named > 0.0 && named <= 1.0 + 1e-12,
        "{what} mode {k}: {named}"
    );
}

/// Whether a name says the mode is the road wheels'.
fn names_wheels(name: &str) -> bool {
    name.starts_with("wheel ")
}

/// With 50 identical stations a side the general eigensolver returns, for
/// the members of the cluster of equal wheel-hop eigenvalues, vectors that
/// grow past 1e300 (shares NaN, the mode named `hull bounce` as the first
/// DOF); and the collective modes in which every wheel moves with the hull
/// were named after the hull DOF holding 7 % of the energy. Now every share
/// is finite and sums to 1, every mode whose energy is mostly in the wheels
/// is named as a wheel mode, and the cluster's members get distinct shapes.
#[test]
fn fifty_stations_a_side_have_finite_shares_and_wheel_names() {
    let v = fifty_a_side();
    let m = Model::from_vehicle(&v);
    let undamped = modal::undamped(&m).unwrap();
    let damped = modal::damped(&m).unwrap();
    assert_eq!(undamped.len(), 104);
    assert_eq!(damped.len(), 104, "all oscillatory: one per conjugate pair");
    let wheel_total = |shares: &[f64]| shares[Dof::wheel(0).index()..].iter().sum::<f64>();
    for (what, list) in [
        (
            "undamped",
            undamped
                .iter()
                .map(|md| {
                    (
                        md.name.as_str(),
                        md.energy_share,
                        md.energy_shares.as_slice(),
                    )
                })
                .collect::<Vec<_>>(),
        ),
        (
            "damped",
            damped
                .iter()
                .map(|md| {
                    (
                        md.name.as_str(),
                        md.energy_share,
                        md.energy_shares.as_slice(),
                    )
                })
                .collect(),
        ),
    ] {
        for (k, (name, named, shares)) in list.iter().enumerate() {
            check_shares(what, k, shares, *named);
            if wheel_total(shares) > 0.5 {
                assert!(
                    names_wheels(name),
                    "{what} mode {k} `{name}`: wheels hold {:.3}",
                    wheel_total(shares)
                );
            }
        }
        // The hull and seat modes keep their names.
        for dof_name in ["hull bounce", "hull pitch", "hull roll", "seat bounce"] {
            assert!(
                list.iter().any(|(n, s, _)| *n == dof_name && *s > 0.7),
                "{what}: no {dof_name}"
            );
        }
    }
    // The damped wheel-hop cluster (all stations alike: 5.288 Hz damped).
    let cluster: Vec<&modal::DampedMode> = damped
        .iter()
        // Modes 8 to 101 of 104 in frequency order.
        .filter(|d| (d.frequency_hz - damped[30].frequency_hz).abs() < 1e-6)
        .collect();
    assert!(cluster.len() >= 90, "cluster of {}", cluster.len());
    let mut names: Vec<&str> = cluster.iter().map(|d| d.name.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert!(
        names.len() > cluster.len() / 2,
        "{} distinct names in {}",
        names.len(),
        cluster.len()
    );
}

/// The BMP-II's names are those of the paper's modes (unchanged by the
/// collective-wheel rule).
#[test]
fn the_bmp2_mode_names_are_unchanged() {
    let m = Model::from_vehicle(&Vehicle::bmp2());
    let names: Vec<String> = modal::undamped(&m)
        .unwrap()
        .into_iter()
        .map(|md| md.name)
        .collect();
    assert_eq!(
        &names[..4],
        ["hull pitch", "hull bounce", "hull roll", "seat bounce"]
    );
    assert!(
        names[4..]
            .iter()
            .all(|n| n.starts_with("wheel ") && n.ends_with(" bounce") && !n.contains("hop"))
    );
}

/// One factorisation per frequency for every input and output gives exactly
/// the values of one solve per (input, output, frequency), for the BMP-II and
/// for 50 stations a side (where the report used to spend minutes on the
/// per-station solves).
#[test]
fn frequency_responses_of_many_inputs_equal_the_single_responses() {
    use trackride::transmissibility::{
        FrfInput, LinearOutput, frequency_response, frequency_responses,
    };
    for v in [Vehicle::bmp2(), fifty_a_side()] {
        let m = Model::from_vehicle(&v);
        let names = ["accel_hull_cg", "accel_seat", "pitch_rate"];
        let outputs: Vec<LinearOutput> = names
            .iter()
            .map(|n| LinearOutput::by_name(&v, &m, n).unwrap())
            .collect();
        let refs: Vec<&LinearOutput> = outputs.iter().collect();
        let mut inputs = vec![FrfInput::Road {
            speed_mps: 4.0,
            right_phase_rad: 0.5,
        }];
        inputs.extend((0..v.stations.len()).step_by(7).map(FrfInput::Station));
        let freqs = [0.3, 1.7, 6.15, 12.0];
        let all = frequency_responses(&v, &m, &refs, &inputs, &freqs).unwrap();
        for (i, input) in inputs.iter().enumerate() {
            for (k, o) in outputs.iter().enumerate() {
                let one = frequency_response(&v, &m, o, None, *input, &freqs).unwrap();
                assert_eq!(all[i][k], one, "{input:?} → {}", o.name);
            }
        }
    }
}

/// A state larger than one register panel marches with the road terms of a
/// block of steps in one product (`LinearDiscretization::batched`): the
/// same motion as the plain step `x ← Φ x + (Γ₁ − Γ₂) r₀ + Γ₂ r₁`, to
/// round-off, for 50 stations a side over the bumps.
#[test]
fn the_batched_linear_march_equals_the_plain_step() {
    use trackride::sim::{LinearDiscretization, RoadInput, Simulator, Solver};
    use trackride::terrain::Course;
    let v = fifty_a_side();
    let m = Model::from_vehicle(&v);
    let course = Course::builtin("apg-bumps").unwrap();
    let (speed, dt, duration) = (15.0 / 3.6, 1e-3, 9.0);
    let names = ["disp_hull_cg", "disp_seat", "pitch_rate", "accel_seat"];
    let sim = Simulator::new(&v, &m, dt, Solver::Linear, Some(&names)).unwrap();
    let road = RoadInput::new(&v, &course, speed);
    let r = sim.run(&road, speed, duration, &mut |_| {}).unwrap();
    // The plain step, one sample at a time.
    let disc = LinearDiscretization::new(&m, dt).unwrap();
    let (n, st) = (m.n_dofs(), m.n_stations());
    let mut x = vec![0.0; 2 * n];
    let mut x_next = vec![0.0; 2 * n];
    let mut work = vec![0.0; 2 * n + 2 * st];
    let (mut r0, mut rd) = (vec![0.0; st], vec![0.0; st]);
    let mut r1 = vec![0.0; st];
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    road.eval(0.0, &mut r0, &mut rd);
    let mut want: [Vec<f64>; 3] = [vec![0.0], vec![0.0], vec![0.0]];
    for k in 1..r.time_s.len() {
        road.eval(r.time_s[k], &mut r1, &mut rd);
        disc.step(&x, &r0, &r1, &mut work, &mut x_next);
        std::mem::swap(&mut x, &mut x_next);
        std::mem::swap(&mut r0, &mut r1);
        disc.q_and_qd(&x, &r0, &mut q, &mut qd);
        want[0].push(q[Dof::HULL_BOUNCE.index()]);
        want[1].push(q[Dof::SEAT_BOUNCE.index()]);
        want[2].push(qd[Dof::HULL_PITCH.index()]);
    }
    for (name, want) in names.iter().zip(&want) {
        let got = &r.channel(name).unwrap().data;
        let scale = want.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
        assert!(scale > 0.0, "{name} moves");
        let err = got
            .iter()
            .zip(want)
            .fold(0.0_f64, |a, (g, w)| a.max((g - w).abs()));
        assert!(err <= 1e-11 * scale, "{name}: {err:e} of {scale:e}");
    }
    assert!(
        r.channel("accel_seat")
            .unwrap()
            .data
            .iter()
            .all(|v| v.is_finite())
    );
}

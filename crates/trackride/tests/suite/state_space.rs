//! The exported state space (`trackride::model::state_space`) against the
//! model's matrices, against the time simulation's channels, and its
//! first-order-hold discretisation against a power series.

// Numerical loops index several arrays in step; the indexed loop reads like the maths.
#![allow(clippy::needless_range_loop, non_snake_case)]

use crate::common;

use trackride::linalg::Matrix;
use trackride::model::outputs::all;
use trackride::model::state_space::{
    self, StateSpace, StateSpaceError, default_outputs, first_order_hold, select_outputs,
};
use trackride::sim::{RoadInput, Solver};
use trackride::study::course::load_course;
use trackride::{Model, Vehicle, statics};

/// The BMP-II's state space with `outputs` (every linear output when `None`).
fn bmp2(outputs: Option<&[&str]>) -> (Vehicle, Model, StateSpace) {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let list = all(&v, &m);
    let chosen = match outputs {
        Some(names) => select_outputs(&list, names).unwrap(),
        None => list.into_iter().filter(|o| o.is_linear()).collect(),
    };
    let st = statics::solve(&v, &m).unwrap();
    let ss = StateSpace::new(&m, &chosen, &st.q).unwrap();
    (v, m, ss)
}

/// Deterministic made-up values in [-scale, scale].
fn values(n: usize, seed: usize, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|i| scale * (((i + 1) * 7919 + seed * 104_729) % 2000) as f64 / 1000.0 - scale)
        .collect()
}

/// `A x + B u` is `[q̇; q̈ − M⁻¹ C_r ṙ]` with `p = q̇ − M⁻¹ C_r r` and `q̈`
/// from `M q̈ = K_r r + C_r ṙ − K q − C q̇`, summed plainly from the model's
/// matrices; B's ṙ columns are zero.
#[test]
fn a_and_b_are_the_equations_of_motion() {
    let (_, m, ss) = bmp2(None);
    let (n, ns) = (m.n_dofs(), m.n_stations());
    assert_eq!((ss.A.rows(), ss.A.cols()), (2 * n, 2 * n));
    assert_eq!((ss.B.rows(), ss.B.cols()), (2 * n, 2 * ns));
    for seed in 0..5 {
        let q = values(n, seed, 0.05);
        let qd = values(n, seed + 10, 0.5);
        let r = values(ns, seed + 20, 0.05);
        let rd = values(ns, seed + 30, 0.5);
        let mut qdd = vec![0.0; n];
        let mut p = qd.clone();
        for i in 0..n {
            let mut f = 0.0;
            for j in 0..n {
                f -= m.K[(i, j)] * q[j] + m.C[(i, j)] * qd[j];
            }
            for s in 0..ns {
                f += m.K_r[(i, s)] * r[s] + m.C_r[(i, s)] * rd[s];
                p[i] -= m.C_r[(i, s)] / m.M[(i, i)] * r[s];
            }
            qdd[i] = f / m.M[(i, i)];
        }
        let x: Vec<f64> = q.iter().chain(&p).copied().collect();
        let u: Vec<f64> = r.iter().chain(&rd).copied().collect();
        let ax = ss.A.mul_vec(&x);
        let bu = ss.B.mul_vec(&u);
        for i in 0..n {
            let want_qd = qd[i];
            let mut want_pd = qdd[i];
            for s in 0..ns {
                want_pd -= m.C_r[(i, s)] / m.M[(i, i)] * rd[s];
            }
            let got_qd = ax[i] + bu[i];
            let got_pd = ax[n + i] + bu[n + i];
            assert!(
                (got_qd - want_qd).abs() <= 1e-12 * (1.0 + want_qd.abs()),
                "q̇ {i}"
            );
            assert!(
                (got_pd - want_pd).abs() <= 1e-9 * (1.0 + want_pd.abs()),
                "ṗ {i}: {got_pd} vs {want_pd}"
            );
        }
    }
    for i in 0..2 * n {
        for s in ns..2 * ns {
            assert_eq!(ss.B[(i, s)], 0.0);
        }
    }
}

/// Marching the discrete system over the `sine-7m` road with the road the
/// time simulation reads gives, sample by sample, every linear channel of
/// the linear solver's run; so does `C x + D u + y₀` with the state
/// recovered as `x = ξ + Γ₂ u`.
#[test]
fn the_state_space_reproduces_the_simulated_channels() {
    let (v, m, ss) = bmp2(None);
    let dt = 1e-3;
    let duration = 6.0;
    let speed = 30.0 / 3.6;
    let course = load_course("sine-7m").unwrap().course;
    let resp = common::run(&v, &m, &course, speed, duration, dt, Solver::Linear);
    let dss = ss.discretize(dt).unwrap();
    let road = RoadInput::new(&v, &course, speed);
    let mut cursor = road.cursor();
    let ns = m.n_stations();
    let (mut r, mut rd) = (vec![0.0; ns], vec![0.0; ns]);
    let mut xi: Vec<f64> = Vec::new();
    let mut u_last: Vec<f64> = Vec::new();
    let scale: Vec<f64> = ss
        .outputs
        .iter()
        .map(|o| common::max_abs(common::data(&resp, &o.name)).max(1e-300))
        .collect();
    let mut worst: (f64, String) = (0.0, String::new());
    for k in 0..resp.time_s.len() {
        cursor.eval(k as f64 * dt, &mut r, &mut rd);
        let u: Vec<f64> = r.iter().chain(&rd).copied().collect();
        if k == 0 {
            // At rest: x₀ = 0, so ξ₀ = −Γ₂ u₀.
            xi = dss.Gamma2.mul_vec(&u).iter().map(|v| -v).collect();
        } else {
            let a = dss.Ad.mul_vec(&xi);
            let b = dss.Bd.mul_vec(&u_last);
            xi = a.iter().zip(&b).map(|(a, b)| a + b).collect();
        }
        let cd = dss.Cd.mul_vec(&xi);
        let dd = dss.Dd.mul_vec(&u);
        let g = dss.Gamma2.mul_vec(&u);
        let x: Vec<f64> = xi.iter().zip(&g).map(|(a, b)| a + b).collect();
        let y_cont = ss.output(&x, &u);
        u_last = u;
        for (o, sig) in ss.outputs.iter().enumerate() {
            let want = common::data(&resp, &sig.name)[k];
            let y_disc = cd[o] + dd[o] + ss.y0[o];
            for got in [y_disc, y_cont[o]] {
                let err = (got - want).abs() / scale[o];
                if err > worst.0 {
                    worst = (err, format!("{} at sample {k}: {got} vs {want}", sig.name));
                }
            }
        }
    }
    assert!(
        worst.0 < 1e-9,
        "worst relative error {:e}: {}",
        worst.0,
        worst.1
    );
}

/// `Φ = Σ (A h)ᵏ / k!`, `Γ₁ = Σ Aᵏ hᵏ⁺¹ / (k + 1)! B`, `Γ₂ = Σ Aᵏ hᵏ⁺¹ /
/// (k + 2)! B`: the power series, summed to convergence, agrees with the
/// exponential of the block matrix.
#[test]
fn first_order_hold_matches_its_power_series() {
    let (_, m, _) = bmp2(Some(&["accel_hull_cg"]));
    let (A, B) = state_space::p_form(&m);
    let h = 1e-3;
    let foh = first_order_hold(&A, &B, h).unwrap();
    let ns = A.rows();
    let mut phi = Matrix::identity(ns);
    let mut g1 = Matrix::zeros(ns, B.cols());
    let mut g2 = Matrix::zeros(ns, B.cols());
    // term = Aᵏ hᵏ / k!
    let mut term = Matrix::identity(ns);
    for k in 0..60 {
        let tb = term.matmul(&B);
        for i in 0..ns {
            for s in 0..B.cols() {
                g1[(i, s)] += tb[(i, s)] * h / (k as f64 + 1.0);
                g2[(i, s)] += tb[(i, s)] * h / ((k as f64 + 1.0) * (k as f64 + 2.0));
            }
        }
        term = term.matmul(&A);
        for i in 0..ns {
            for j in 0..ns {
                term[(i, j)] *= h / (k as f64 + 1.0);
                phi[(i, j)] += term[(i, j)];
            }
        }
    }
    let close = |a: &Matrix, b: &Matrix, what: &str| {
        let scale = b.max_abs();
        for i in 0..a.rows() {
            for j in 0..a.cols() {
                assert!(
                    (a[(i, j)] - b[(i, j)]).abs() <= 1e-11 * scale,
                    "{what}[{i},{j}]: {} vs {}",
                    a[(i, j)],
                    b[(i, j)]
                );
            }
        }
    };
    close(&foh.phi, &phi, "Φ");
    close(&foh.gamma1, &g1, "Γ₁");
    close(&foh.gamma2, &g2, "Γ₂");
}

/// The static parts: a suspension force's offset is the unit's static
/// force (statics), the deflections start from zero, and on the flat road
/// at rest (`x = 0`, `u = 0`) every output is its offset.
#[test]
fn offsets_are_the_static_forces() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let st = statics::solve(&v, &m).unwrap();
    let (_, _, ss) = bmp2(None);
    for (i, s) in st.stations.iter().enumerate() {
        let o = ss
            .outputs
            .iter()
            .position(|o| o.name == format!("susp_force_{}", s.name))
            .unwrap();
        assert!(
            (ss.y0[o] - s.suspension_force_n).abs() <= 1e-9 * s.suspension_force_n.abs(),
            "station {i}: {} vs {}",
            ss.y0[o],
            s.suspension_force_n
        );
        let d = ss
            .outputs
            .iter()
            .position(|o| o.name == format!("susp_defl_{}", s.name))
            .unwrap();
        assert_eq!(ss.y0[d], 0.0);
    }
    let zero_x = vec![0.0; ss.A.rows()];
    let zero_u = vec![0.0; ss.B.cols()];
    assert_eq!(ss.output(&zero_x, &zero_u), ss.y0);
}

/// The default outputs, names and units; the display units scale the rate
/// rows by 180/π and nothing else.
#[test]
fn default_outputs_and_display_units() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let list = all(&v, &m);
    let names: Vec<String> = default_outputs(&list).into_iter().map(|o| o.name).collect();
    let n_st = m.n_stations();
    assert_eq!(names.len(), 4 + 2 * n_st);
    for want in ["accel_hull_cg", "accel_seat", "pitch_rate", "roll_rate"] {
        assert!(names.iter().any(|n| n == want), "{want}");
    }
    assert!(
        names
            .iter()
            .filter(|n| n.starts_with("susp_force_"))
            .count()
            == n_st
    );
    assert!(names.iter().filter(|n| n.starts_with("susp_defl_")).count() == n_st);
    let st = statics::solve(&v, &m).unwrap();
    let si = StateSpace::new(&m, &default_outputs(&list), &st.q).unwrap();
    let shown = si.clone().in_display_units();
    for (o, sig) in shown.outputs.iter().enumerate() {
        let s = if sig.name.ends_with("_rate") {
            assert_eq!(sig.unit, "deg/s");
            180.0 / std::f64::consts::PI
        } else {
            assert_eq!(sig.unit, si.outputs[o].unit);
            1.0
        };
        for c in 0..si.C.cols() {
            assert!((shown.C[(o, c)] - s * si.C[(o, c)]).abs() <= 1e-15 * shown.C[(o, c)].abs());
        }
    }
    assert_eq!(si.states[0].name, "q_hull_bounce");
    assert_eq!(si.states[m.n_dofs() + 1].name, "p_hull_pitch");
    assert_eq!(si.states[m.n_dofs() + 1].unit, "rad/s");
    assert_eq!(si.inputs[0].name, format!("road_{}", m.station_names[0]));
    assert_eq!(
        si.inputs[n_st].name,
        format!("road_vel_{}", m.station_names[0])
    );
}

/// Refusals: an unknown or non-linear channel, a channel twice, a bad step,
/// a static displacement of the wrong length.
#[test]
fn refusals_name_the_channel() {
    let v = Vehicle::bmp2();
    let m = Model::from_vehicle(&v);
    let list = all(&v, &m);
    assert_eq!(
        select_outputs(&list, &["accel_seat", "nope"]).unwrap_err(),
        StateSpaceError::UnknownOutput {
            name: "nope".into()
        }
    );
    let e = select_outputs(&list, &["lift_off_L1"]).unwrap_err();
    assert!(e.to_string().contains("lift_off_L1"), "{e}");
    assert!(matches!(e, StateSpaceError::NotLinear { .. }));
    assert!(matches!(
        select_outputs(&list, &["accel_seat", "accel_seat"]).unwrap_err(),
        StateSpaceError::Duplicate { .. }
    ));
    let lift: Vec<_> = list.iter().filter(|o| !o.is_linear()).cloned().collect();
    assert!(!lift.is_empty());
    let st = statics::solve(&v, &m).unwrap();
    assert!(matches!(
        StateSpace::new(&m, &lift, &st.q),
        Err(StateSpaceError::NotLinear { .. })
    ));
    assert!(matches!(
        StateSpace::new(&m, &[], &st.q[1..]),
        Err(StateSpaceError::StaticLength { .. })
    ));
    let ss = StateSpace::new(&m, &default_outputs(&list), &st.q).unwrap();
    for dt in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            ss.discretize(dt),
            Err(StateSpaceError::BadStep { .. })
        ));
    }
}

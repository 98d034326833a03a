//! Calibration: the bounded least-squares solver on published problems, the
//! recovery of known parameters from targets computed with a perturbed
//! vehicle (modal and measured), mode tracking through a frequency
//! crossing, and refused files.

use std::path::{Path, PathBuf};

use trackride::Model;
use trackride::measured::synthetic::{self, SyntheticSpec};
use trackride::modal;
use trackride::model::Dof;
use trackride::study::calibrate::least_squares::{Options, minimize};
use trackride::study::calibrate::{self, Target, Tracker};
use trackride::vehicle::VehicleDocument;

const INF: f64 = f64::INFINITY;

fn free(n: usize) -> (Vec<f64>, Vec<f64>) {
    (vec![-INF; n], vec![INF; n])
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackride-calibrate-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

// ---------------------------------------------------------------------------
// The solver on Moré, Garbow & Hillstrom (1981) problems and bounded cases
// with known solutions.

/// MGH 1, Rosenbrock: r = (10 (x₂ − x₁²), 1 − x₁) from (−1.2, 1); minimum 0 at (1, 1).
#[test]
fn rosenbrock_reaches_its_minimum() {
    let f =
        |x: &[f64]| -> Result<Vec<f64>, ()> { Ok(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]) };
    let (lo, hi) = free(2);
    let s = minimize(f, &[-1.2, 1.0], &lo, &hi, &Options::default()).unwrap();
    assert!(s.termination.converged(), "{:?}", s.termination);
    assert!(
        (s.x[0] - 1.0).abs() < 1e-6 && (s.x[1] - 1.0).abs() < 1e-6,
        "{:?}",
        s.x
    );
    assert!(s.cost < 1e-12, "{}", s.cost);
    assert!(
        (s.cost_initial - 24.2).abs() < 1e-9,
        "F(x0) = 24.2: {}",
        s.cost_initial
    );
}

/// MGH 2, Freudenstein–Roth from (0.5, −2): the global minimum 0 at (5, 4)
/// or the local one F = 48.9842536792 at (11.41…, −0.8968…).
#[test]
fn freudenstein_roth_reaches_a_published_minimum() {
    let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
        Ok(vec![
            -13.0 + x[0] + ((5.0 - x[1]) * x[1] - 2.0) * x[1],
            -29.0 + x[0] + ((x[1] + 1.0) * x[1] - 14.0) * x[1],
        ])
    };
    let (lo, hi) = free(2);
    let s = minimize(f, &[0.5, -2.0], &lo, &hi, &Options::default()).unwrap();
    assert!(s.termination.converged(), "{:?}", s.termination);
    let global = s.cost < 1e-12 && (s.x[0] - 5.0).abs() < 1e-6 && (s.x[1] - 4.0).abs() < 1e-6;
    let local = (s.cost - 48.984_253_679_2).abs() < 1e-6
        && (s.x[0] - 11.412_779).abs() < 1e-4
        && (s.x[1] + 0.896_805).abs() < 1e-4;
    assert!(global || local, "x = {:?}, F = {}", s.x, s.cost);
}

/// MGH 12, Box three-dimensional (m = 10) from (0, 10, 20): minimum 0 at
/// (1, 10, 1) (or at (10, 1, −1), or on the line x₁ = x₂, x₃ = 0).
#[test]
fn box_3d_reaches_a_zero_residual_solution() {
    let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
        Ok((1..=10)
            .map(|i| {
                let t = 0.1 * i as f64;
                (-t * x[0]).exp() - (-t * x[1]).exp() - x[2] * ((-t).exp() - (-10.0 * t).exp())
            })
            .collect())
    };
    let (lo, hi) = free(3);
    let s = minimize(f, &[0.0, 10.0, 20.0], &lo, &hi, &Options::default()).unwrap();
    assert!(s.cost < 1e-14, "F = {}, x = {:?}", s.cost, s.x);
    let near = |a: [f64; 3]| (0..3).all(|k| (s.x[k] - a[k]).abs() < 1e-5);
    let on_line = (s.x[0] - s.x[1]).abs() < 1e-5 && s.x[2].abs() < 1e-5;
    assert!(
        near([1.0, 10.0, 1.0]) || near([10.0, 1.0, -1.0]) || on_line,
        "{:?}",
        s.x
    );
}

/// Rosenbrock with x₁ ≤ 0.5: for any x₁ the best x₂ = x₁² zeroes the first
/// residual, so the minimum lies on the bound, (0.5, 0.25) with F = 0.25.
#[test]
fn bounded_rosenbrock_stops_on_the_bound() {
    let f =
        |x: &[f64]| -> Result<Vec<f64>, ()> { Ok(vec![10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0]]) };
    let s = minimize(
        f,
        &[-1.2, 1.0],
        &[-INF, -INF],
        &[0.5, INF],
        &Options::default(),
    )
    .unwrap();
    assert!(s.termination.converged(), "{:?}", s.termination);
    assert!((s.x[0] - 0.5).abs() < 1e-12, "{:?}", s.x);
    assert!((s.x[1] - 0.25).abs() < 1e-6, "{:?}", s.x);
    assert!((s.cost - 0.25).abs() < 1e-9, "{}", s.cost);
}

/// A straight-line fit y = a + b t with b ≤ b_max below the free slope:
/// b = b_max and a = mean(y − b_max t), exactly.
#[test]
fn bounded_line_fit_has_its_exact_solution() {
    let t: Vec<f64> = (0..8).map(f64::from).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|t| 1.0 + 2.0 * t + 0.3 * (t * 1.7).sin())
        .collect();
    let b_max = 1.5;
    let f = |x: &[f64]| -> Result<Vec<f64>, ()> {
        Ok(t.iter().zip(&y).map(|(t, y)| x[0] + x[1] * t - y).collect())
    };
    let s = minimize(
        f,
        &[0.0, 0.0],
        &[-INF, -INF],
        &[INF, b_max],
        &Options::default(),
    )
    .unwrap();
    let a = y.iter().zip(&t).map(|(y, t)| y - b_max * t).sum::<f64>() / t.len() as f64;
    assert_eq!(s.x[1], b_max);
    assert!((s.x[0] - a).abs() < 1e-8, "{} vs {a}", s.x[0]);
}

// ---------------------------------------------------------------------------
// Modal calibration.

const RATE: &str = "suspensions.*.spring.wheel_rate_n_per_m";

/// The undamped frequency of the mode in which `dof` holds the largest
/// energy share (the reference matching, for computing targets).
fn frequency_of(doc: &VehicleDocument, dof: Dof) -> f64 {
    let model = Model::from_vehicle(&doc.vehicle().unwrap());
    let modes = modal::undamped(&model).unwrap();
    let shares: Vec<&[f64]> = modes.iter().map(|m| m.energy_shares.as_slice()).collect();
    let k = modal::assign_modes_to_dofs(&shares, &[dof])[0].unwrap();
    modes[k].frequency_hz
}

/// Five modal targets computed with a vehicle whose wheel rate, pad
/// stiffness and hull inertias were changed; the calibration from the file's
/// values recovers all four to 0.1 %.
#[test]
fn modal_targets_recover_four_perturbed_parameters() {
    let doc = VehicleDocument::bmp2();
    let truth = [
        (RATE, 90_000.0),
        ("ground.stiffness_n_per_m", 95_000.0),
        ("hull.pitch_inertia_kg_m2", 26_000.0),
        ("hull.roll_inertia_kg_m2", 8_800.0),
    ];
    let perturbed = doc.with_values(&truth, None).unwrap();
    let dofs = [
        ("hull bounce", Dof::HULL_BOUNCE),
        ("hull pitch", Dof::HULL_PITCH),
        ("hull roll", Dof::HULL_ROLL),
        ("seat bounce", Dof::SEAT_BOUNCE),
        ("wheel L1 bounce", Dof::wheel(0)),
    ];
    let mut text = String::from("vehicle = \"bmp2\"\n");
    let bounds = [
        "[30000, 300000]",
        "[30000, 1000000]",
        "[10000, 60000]",
        "[3000, 20000]",
    ];
    for ((path, _), b) in truth.iter().zip(bounds) {
        text.push_str(&format!(
            "[[parameters]]\npath = \"{path}\"\nbounds = {b}\n"
        ));
    }
    for (name, dof) in dofs {
        text.push_str(&format!(
            "[[targets]]\nkind = \"mode\"\nmode = \"{name}\"\nfrequency_hz = {}\n",
            frequency_of(&perturbed, dof)
        ));
    }
    let spec = calibrate::parse(&text, "modal.toml", Path::new(".")).unwrap();
    let c = calibrate::calibrate(&spec).unwrap();
    assert!(c.converged, "{:?}: {:?}", c.termination, c.warnings);
    assert!(
        c.cost_final < 1e-12 * c.cost_initial.max(1.0),
        "{} → {}",
        c.cost_initial,
        c.cost_final
    );
    for (p, (path, want)) in c.parameters.iter().zip(truth) {
        assert_eq!(p.path, path);
        let err = (p.fitted - want).abs() / want;
        assert!(
            err < 1e-3,
            "{path}: fitted {} vs {want} ({:.3} %)",
            p.fitted,
            100.0 * err
        );
        assert!(p.at_bound.is_none());
    }
    for t in &c.targets {
        assert!((t.fitted - t.target).abs() < 1e-6 * t.target, "{t:?}");
    }
    // 5 targets, 4 parameters: σ² = F / (m − n) exists; the correlation is
    // a symmetric matrix with a unit diagonal.
    assert_eq!(c.residual_count, 5);
    assert!(c.parameters.iter().all(|p| p.std_error.is_some()));
    let r = c.correlation.as_ref().unwrap();
    assert_eq!(r.len(), 4);
    for (i, row) in r.iter().enumerate() {
        assert!((row[i] - 1.0).abs() < 1e-12);
        for (j, &rij) in row.iter().enumerate() {
            assert!((rij - r[j][i]).abs() < 1e-12 && rij.abs() <= 1.0 + 1e-12);
        }
    }
    // The fitted document carries the values and their provenance.
    let v = c.document.vehicle().unwrap();
    assert!((v.hull.roll_inertia_kg_m2.value - 8_800.0).abs() < 8.8);
    let source = v.hull.roll_inertia_kg_m2.source.clone().unwrap();
    assert!(
        source.starts_with("calibrated to modal.toml: hull bounce"),
        "{source}"
    );
}

/// A parameter no target depends on (the seat's x position barely moves
/// any frequency; the turret sensor's moves none) is named as unidentifiable.
#[test]
fn a_parameter_without_effect_is_named() {
    let text = "vehicle = \"bmp2\"\n\
        [[parameters]]\npath = \"suspensions.*.spring.wheel_rate_n_per_m\"\nbounds = [30000, 300000]\n\
        [[parameters]]\npath = \"sensors.0.x_m\"\nbounds = [-1, 1]\n\
        [[targets]]\nkind = \"mode\"\nmode = \"hull bounce\"\nfrequency_hz = 1.5\n\
        [[targets]]\nkind = \"mode\"\nmode = \"hull pitch\"\nfrequency_hz = 1.3\n";
    let spec = calibrate::parse(text, "x.toml", Path::new(".")).unwrap();
    let c = calibrate::calibrate(&spec).unwrap();
    assert!(
        c.warnings
            .iter()
            .any(|w| w.contains("cannot identify sensors.0.x_m")),
        "{:?}",
        c.warnings
    );
    assert!(c.correlation.is_none());
    assert!(c.parameters.iter().all(|p| p.std_error.is_none()));
}

/// Raising the roll inertia moves the roll mode down through the pitch
/// mode. A target tracked by MAC stays with the roll shape: its frequency
/// after the crossing is the mode in which roll dominates, which by then has
/// another place in the frequency order.
#[test]
fn mode_tracking_follows_the_roll_mode_through_the_pitch_mode() {
    let doc = VehicleDocument::bmp2();
    let targets_text = "vehicle = \"bmp2\"\n[[parameters]]\npath = \"hull.roll_inertia_kg_m2\"\nbounds = [3000, 60000]\n\
        [[targets]]\nkind = \"mode\"\nmode = \"hull roll\"\nfrequency_hz = 1.0\n\
        [[targets]]\nkind = \"mode\"\nmode = \"hull pitch\"\nfrequency_hz = 1.0\n";
    let spec = calibrate::parse(targets_text, "x.toml", Path::new(".")).unwrap();
    let v0 = doc.vehicle().unwrap();
    let tracker = Tracker::new(&spec.targets, &v0, &Model::from_vehicle(&v0)).unwrap();
    let order_of = |model: &Model, f: f64| {
        let modes = modal::undamped(model).unwrap();
        modes
            .iter()
            .position(|m| (m.frequency_hz - f).abs() < 1e-12)
            .unwrap()
    };
    let mut first = None;
    let mut last = None;
    let mut previous_roll = f64::INFINITY;
    for ir in [7_659.46, 15_000.0, 25_000.0, 40_000.0, 60_000.0] {
        let d = doc
            .with_values(&[("hull.roll_inertia_kg_m2", ir)], None)
            .unwrap();
        let v = d.vehicle().unwrap();
        let model = Model::from_vehicle(&v);
        let rows = tracker.rows(&spec.targets, &v, &model).unwrap();
        let (roll, pitch) = (rows[0].model, rows[1].model);
        assert!(
            roll < previous_roll,
            "roll falls as I_r rises: {roll} at {ir}"
        );
        previous_roll = roll;
        // The tracked roll mode is the one whose energy is mostly roll.
        let modes = modal::undamped(&model).unwrap();
        let k = order_of(&model, roll);
        assert!(
            modes[k].energy_shares[Dof::HULL_ROLL.index()] > 0.5,
            "{ir}: {:?}",
            modes[k].name
        );
        let kp = order_of(&model, pitch);
        assert!(
            modes[kp].energy_shares[Dof::HULL_PITCH.index()] > 0.5,
            "{ir}"
        );
        first.get_or_insert((roll, pitch, k));
        last = Some((roll, pitch, k));
    }
    let (r0, p0, k0) = first.unwrap();
    let (r1, p1, k1) = last.unwrap();
    assert!(
        r0 > p0 && r1 < p1,
        "the frequencies cross: {r0} > {p0}, then {r1} < {p1}"
    );
    assert_ne!(
        k0, k1,
        "the roll mode changed its place in the frequency order"
    );
}

/// The calibration follows the roll mode too: a roll target below the
/// pitch mode is reached by raising the roll inertia across the crossing.
#[test]
fn a_roll_target_below_pitch_is_reached_across_the_crossing() {
    let doc = VehicleDocument::bmp2();
    let truth = 50_000.0;
    let f = frequency_of(
        &doc.with_values(&[("hull.roll_inertia_kg_m2", truth)], None)
            .unwrap(),
        Dof::HULL_ROLL,
    );
    let pitch = frequency_of(&doc, Dof::HULL_PITCH);
    assert!(f < pitch, "{f} below pitch {pitch}");
    let text = format!(
        "vehicle = \"bmp2\"\n[[parameters]]\npath = \"hull.roll_inertia_kg_m2\"\nbounds = [3000, 60000]\n\
         [[targets]]\nkind = \"mode\"\nmode = \"hull roll\"\nfrequency_hz = {f}\n"
    );
    let spec = calibrate::parse(&text, "x.toml", Path::new(".")).unwrap();
    let c = calibrate::calibrate(&spec).unwrap();
    assert!(
        (c.parameters[0].fitted - truth).abs() < 1e-3 * truth,
        "{:?}",
        c.parameters[0]
    );
    // One target, one parameter: no residual degree of freedom.
    assert!(c.parameters[0].std_error.is_none());
}

// ---------------------------------------------------------------------------
// Measured calibration.

/// A synthetic set made with a perturbed vehicle (no gain error, 2 % noise):
/// the RMS of four channels recover the wheel rate and the front damper
/// rate to 2 %.
#[test]
fn a_synthetic_measured_set_recovers_two_parameters() {
    let doc = VehicleDocument::bmp2();
    let rate = 95_000.0;
    let damper = 3_800.0;
    let damper_path = "suspensions.front_damped.damper.compression_n_s_per_m";
    let truth = doc
        .with_values(&[(RATE, rate), (damper_path, damper)], None)
        .unwrap();
    let mut s = SyntheticSpec::example();
    s.noise_fraction = 0.02;
    for c in &mut s.channels {
        c.gain = 1.0;
    }
    let dir = temp_dir("measured");
    let set_dir = dir.join("set");
    std::fs::create_dir_all(&set_dir).unwrap();
    for (name, text) in synthetic::make(&truth.vehicle().unwrap(), "bmp2", &s).unwrap() {
        std::fs::write(set_dir.join(name), text).unwrap();
    }
    let text = format!(
        "vehicle = \"bmp2\"\n\
         [[parameters]]\npath = \"{RATE}\"\nbounds = [40000, 200000]\n\
         [[parameters]]\npath = \"{damper_path}\"\nbounds = [1000, 10000]\n\
         [[targets]]\nkind = \"measured\"\nmanifest = \"set/manifest.toml\"\n\
         channels = [\"hull_cg\", \"hull_station1\", \"seat\", \"pitch_gyro\"]\nquantity = \"rms\"\n"
    );
    let file = dir.join("measured.toml");
    std::fs::write(&file, text).unwrap();
    let spec = calibrate::load(&file).unwrap();
    assert!(matches!(spec.targets[0], Target::Measured(_)));
    let c = calibrate::calibrate(&spec).unwrap();
    assert!(c.cost_final < c.cost_initial, "{c:?}");
    for (p, want) in c.parameters.iter().zip([rate, damper]) {
        let err = (p.fitted - want).abs() / want;
        assert!(
            err < 0.02,
            "{}: fitted {} vs {want} ({:.2} %)",
            p.path,
            p.fitted,
            100.0 * err
        );
    }
    assert_eq!(c.targets.len(), 4);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------------------
// Refused files.

fn refused(text: &str) -> String {
    calibrate::parse(text, "cal.toml", Path::new("."))
        .unwrap_err()
        .to_string()
}

const HEAD: &str =
    "vehicle = \"bmp2\"\n[[parameters]]\npath = \"hull.mass_kg\"\nbounds = [8000, 14000]\n";
const MODE: &str = "[[targets]]\nkind = \"mode\"\nmode = \"hull bounce\"\nfrequency_hz = 2.38\n";

#[test]
fn bad_files_name_the_file_line_and_field() {
    let e = refused(&format!("{HEAD}{MODE}colour = 1\n"));
    assert!(e.starts_with("cal.toml:9:") && e.contains("colour"), "{e}");
    let e = refused(&format!(
        "{HEAD}{}",
        MODE.replace("hull bounce", "hull bonce")
    ));
    assert!(
        e.starts_with("cal.toml:7:") && e.contains("targets[0].mode"),
        "{e}"
    );
    assert!(
        e.contains("`hull pitch`") && e.contains("`wheel L3 bounce`"),
        "lists the names: {e}"
    );
    let e = refused(&format!(
        "{}{MODE}",
        HEAD.replace("[8000, 14000]", "[14000, 8000]")
    ));
    assert!(
        e.starts_with("cal.toml:4:")
            && e.contains("parameters[0].bounds")
            && e.contains("reversed"),
        "{e}"
    );
    let e = refused(&format!(
        "{}{MODE}",
        HEAD.replace("[8000, 14000]", "[11000, 14000]")
    ));
    assert!(
        e.contains("parameters[0].bounds") && e.contains("excludes"),
        "{e}"
    );
    let e = refused(&format!(
        "{}{MODE}",
        HEAD.replace("hull.mass_kg", "hull.mas_kg")
    ));
    assert!(
        e.starts_with("cal.toml:3:") && e.contains("parameters[0].path"),
        "{e}"
    );
    let e = refused(&format!(
        "{}{MODE}",
        HEAD.replace("hull.mass_kg", "stations.*.wheel_mass_kg")
    ));
    assert!(e.contains("scale_bounds"), "{e}");
    let e = refused(&format!(
        "{HEAD}[[targets]]\nkind = \"measured\"\nmanifest = \"nowhere/manifest.toml\"\nchannels = [\"seat\"]\nquantity = \"rms\"\n"
    ));
    assert!(
        e.starts_with("cal.toml:7:") && e.contains("targets[0].manifest"),
        "{e}"
    );
    let e = refused(&format!("{HEAD}{MODE}quantity = \"rms\"\n"));
    assert!(
        e.contains("targets[0].quantity") && e.contains("`measured`"),
        "{e}"
    );
    let e = refused(&format!("{HEAD}{}", MODE.replace("mode\"", "modal\"")));
    assert!(e.contains("targets[0].kind") && e.contains("`mode`"), "{e}");
    let e = refused(&format!("{HEAD}{}", MODE.replace("2.38", "-1")));
    assert!(e.contains("targets[0].frequency_hz"), "{e}");
    let e = refused(&format!("{}{MODE}", HEAD.replace("bmp2", "nothere.toml")));
    assert!(e.starts_with("cal.toml:1:") && e.contains("vehicle"), "{e}");
}

#[test]
fn an_unknown_channel_lists_the_sets_channels() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let text = format!(
        "{HEAD}[[targets]]\nkind = \"measured\"\nmanifest = \"examples/measured-bmp2-synthetic/manifest.toml\"\nchannels = [\"hull_cg\", \"sete\"]\nquantity = \"rms\"\n"
    );
    let e = calibrate::parse(&text, "cal.toml", &repo)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("cal.toml:8:") && e.contains("sete") && e.contains("hull_station1"),
        "{e}"
    );
}

/// The `psd` and `time` quantities on the committed example set: one row
/// per channel, `K` band bins or `N` window samples of residuals, finite,
/// and a fit that does not raise the cost.
#[test]
fn psd_and_time_targets_give_their_residuals() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (quantity, extra) in [("psd", "band_hz = [0.5, 10]\n"), ("time", "")] {
        let text = format!(
            "vehicle = \"bmp2\"\n[[parameters]]\npath = \"{RATE}\"\nbounds = [50000, 120000]\n\
             [[targets]]\nkind = \"measured\"\nmanifest = \"examples/measured-bmp2-synthetic\"\n\
             channels = [\"hull_cg\", \"seat\"]\nquantity = \"{quantity}\"\n{extra}"
        );
        let spec = calibrate::parse(&text, "cal.toml", &repo).unwrap();
        let v = spec.vehicle.document.vehicle().unwrap();
        let model = Model::from_vehicle(&v);
        let tracker = Tracker::new(&spec.targets, &v, &model).unwrap();
        let rows = tracker.rows(&spec.targets, &v, &model).unwrap();
        assert_eq!(rows.len(), 2, "{quantity}");
        for r in &rows {
            assert!(r.residuals.len() > 10, "{quantity}: {}", r.residuals.len());
            assert!(r.residuals.iter().all(|x| x.is_finite()), "{quantity}");
            assert!(r.target > 0.0 && r.model > 0.0, "{quantity}: {r:?}");
        }
        let c = calibrate::calibrate(&spec).unwrap();
        assert!(c.cost_final <= c.cost_initial, "{quantity}: {c:?}");
    }
    let e = calibrate::parse(
        "vehicle = \"bmp2\"\n[[parameters]]\npath = \"hull.mass_kg\"\nbounds = [8000, 14000]\n\
         [[targets]]\nkind = \"measured\"\nmanifest = \"examples/measured-bmp2-synthetic\"\n\
         channels = [\"seat\"]\nquantity = \"rms\"\nband_hz = [1, 2]\n",
        "cal.toml",
        &repo,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("targets[0].band_hz") && e.contains("psd"), "{e}");
}

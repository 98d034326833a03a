//! Measured data against the model: a SYNTHETIC set made from a simulation
//! with a known lag, gain error, noise and sample rate must be recovered,
//! and every kind of bad manifest or CSV must give an error naming the
//! file, the field or column, and the line.

use std::path::{Path, PathBuf};

use trackride::InputError;
use trackride::Vehicle;
use trackride::measured::manifest::model_channel_kind;
use trackride::measured::synthetic::{self, SyntheticSpec};
use trackride::measured::{self, MeasuredError};
use trackride::model::{ChannelKind, Model, outputs};

/// A record can name every linear output of the one output definition, with
/// its kind, and nothing else: not an indicator, not an unknown name. The
/// names of the former hand-written list keep their kinds.
#[test]
fn locations_are_the_linear_outputs_with_their_kinds() {
    let hydro = include_str!("../../../../vehicles/bmp2-hydropneumatic.toml");
    for v in [
        Vehicle::bmp2(),
        Vehicle::from_toml_str(hydro, "hydro.toml").unwrap(),
    ] {
        let m = Model::from_vehicle(&v);
        let all = outputs::all(&v, &m);
        for o in &all {
            let want = o.is_linear().then_some(o.kind);
            assert_eq!(model_channel_kind(&v, &o.name), want, "{}", o.name);
        }
        assert!(
            all.iter().any(|o| !o.is_linear()),
            "lift-off indicators exist"
        );
        use ChannelKind::{Acceleration, AngularRate, Displacement, Force};
        let mut named = vec![
            ("accel_hull_cg".to_string(), Acceleration),
            ("accel_seat".into(), Acceleration),
            ("accel_seat_floor".into(), Acceleration),
            ("pitch_rate".into(), AngularRate),
            ("roll_rate".into(), AngularRate),
            ("disp_hull_cg".into(), Displacement),
            ("disp_seat".into(), Displacement),
            ("disp_seat_floor".into(), Displacement),
            ("hull_force_total".into(), Force),
            ("hull_force_dyn".into(), Force),
        ];
        for s in &v.stations {
            for (prefix, kind) in [
                ("accel_hull_", Acceleration),
                ("accel_wheel_", Acceleration),
                ("road_", Displacement),
                ("susp_defl_", Displacement),
                ("susp_force_", Force),
                ("contact_force_", Force),
            ] {
                named.push((format!("{prefix}{}", s.name), kind));
            }
        }
        assert!(!v.sensors.is_empty());
        for s in &v.sensors {
            named.push((format!("accel_sensor_{}", s.name), Acceleration));
        }
        for (name, kind) in &named {
            assert_eq!(model_channel_kind(&v, name), Some(*kind), "{name}");
        }
        for name in [
            "lift_off_L1",
            "accel_turret",
            "accel_hull_",
            "",
            "ACCEL_SEAT",
        ] {
            assert_eq!(model_channel_kind(&v, name), None, "{name}");
        }
    }
}

/// A fresh folder under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackride-measured-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write_set(dir: &Path, files: &[(String, String)]) {
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
}

fn example_files() -> Vec<(String, String)> {
    synthetic::make(&Vehicle::bmp2(), "bmp2", &SyntheticSpec::example()).unwrap()
}

#[test]
fn synthetic_lag_gain_and_rms_are_recovered() {
    let spec = SyntheticSpec::example();
    let dir = temp_dir("recover");
    write_set(&dir, &example_files());
    let set = measured::load(&dir).unwrap();
    assert!(set.synthetic);
    let c = measured::compare(&set).unwrap();
    // The lag to one sample of the common 1 kHz rate.
    let dt = set.dt_s;
    assert!(
        (c.lag.lag_s - spec.lag_s).abs() <= dt,
        "lag {} s, truth {} s",
        c.lag.lag_s,
        spec.lag_s
    );
    assert!((c.lag.lag_samples - spec.lag_s / dt).abs() <= 1.0);
    let (_, coefficient) = c.lag.correlated.clone().unwrap();
    assert!(coefficient > 0.8, "{coefficient}");
    for (ch, truth) in c.channels.iter().zip(&spec.channels) {
        // Gain within 1 %.
        assert!(
            (ch.gain / truth.gain - 1.0).abs() < 0.01,
            "{}: gain {} vs {}",
            ch.name,
            ch.gain,
            truth.gain
        );
        // RMS ratio sim/meas between 1/(g √(1 + f²)) and 1/g (noise adds power), with 1 % slack.
        let f = spec.noise_fraction;
        let hi = 1.0 / truth.gain * 1.01;
        let lo = 1.0 / (truth.gain * (1.0 + f * f).sqrt()) * 0.99;
        assert!(
            (lo..=hi).contains(&ch.rms_ratio()),
            "{}: rms ratio {} not in [{lo}, {hi}]",
            ch.name,
            ch.rms_ratio()
        );
        assert!(ch.correlation > 0.99, "{}: ρ = {}", ch.name, ch.correlation);
        assert!(
            (ch.measured_dominant_hz - ch.simulated_dominant_hz).abs()
                <= ch.measured_psd.resolution_hz + 1e-9,
            "{}",
            ch.name
        );
    }
    // Both paper paths measured; the measured pp ratios carry the gain errors.
    assert_eq!(c.transmissibility.len(), 2);
    let t11 = &c.transmissibility[0];
    // H1 carries the ratio of the gain errors (input noise biases it low by
    // 1/(1 + f²) only); the coherence of the pair is the model's, less the noise.
    for (t, g_in, g_out) in [
        (t11, spec.channels[1].gain, spec.channels[0].gain),
        (
            &c.transmissibility[1],
            spec.channels[0].gain,
            spec.channels[2].gain,
        ),
    ] {
        let want = g_out / g_in;
        let got = t.measured_h1 / t.simulated_h1;
        assert!(
            (got / want - 1.0).abs() < 0.03,
            "{}: H1 ratio {got} vs {want}",
            t.label
        );
        let pp = t.measured_pp_ratio / t.simulated_pp_ratio;
        assert!(
            (pp / want - 1.0).abs() < 0.1,
            "{}: pp ratio {pp} vs {want}",
            t.label
        );
        assert!(
            t.measured_coherence <= t.simulated_coherence + 0.02
                && t.measured_coherence > t.simulated_coherence - 0.1,
            "{}: coherence {} vs {}",
            t.label,
            t.measured_coherence,
            t.simulated_coherence
        );
    }
    // Strain → load through the calibration; the static load survives.
    assert_eq!(c.loads.len(), 1);
    let l = &c.loads[0];
    assert!(l.from_strain);
    assert!(
        (l.measured_max_n / l.simulated_max_n - 0.98).abs() < 0.02,
        "{l:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_given_offset_and_a_band_pass_are_applied() {
    let spec = SyntheticSpec::example();
    let dir = temp_dir("offset");
    let mut files = example_files();
    let m = &mut files[0].1;
    *m = m.replace(
        "method = \"xcorr\"\nchannel = \"hull_cg\"\nmax_lag_s = 10.0\nsubsample = true",
        &format!("method = \"offset\"\noffset_s = {}", spec.lag_s),
    );
    *m = m.replace(
        "remove_mean = true",
        "remove_mean = true\nband_pass_hz = [0.3, 20.0]",
    );
    write_set(&dir, &files);
    let set = measured::load(&dir).unwrap();
    let c = measured::compare(&set).unwrap();
    assert_eq!(c.lag.lag_s, spec.lag_s);
    assert!(c.lag.correlated.is_none());
    assert_eq!(c.band_pass_hz, Some((0.3, 20.0)));
    for (ch, truth) in c.channels.iter().zip(&spec.channels) {
        assert!(
            (ch.gain / truth.gain - 1.0).abs() < 0.01,
            "{}: {}",
            ch.name,
            ch.gain
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_nonlinear_solver_can_be_asked_for() {
    let spec = SyntheticSpec::example();
    let dir = temp_dir("nonlinear");
    let mut files = example_files();
    files[0].1 = files[0]
        .1
        .replace("dt_s = 0.001", "dt_s = 0.001\nsolver = \"nonlinear\"");
    write_set(&dir, &files);
    let set = measured::load(&dir).unwrap();
    let c = measured::compare(&set).unwrap();
    assert_eq!(c.response.solver.name(), "nonlinear");
    // The record is linear-model truth; the nonlinear model is close enough
    // on this course to find the same lag.
    assert!(
        (c.lag.lag_s - spec.lag_s).abs() <= 5.0 * set.dt_s,
        "{}",
        c.lag.lag_s
    );
    std::fs::remove_dir_all(&dir).unwrap();
    let bad = broken("solver", "manifest.toml", |t| {
        t.replace("dt_s = 0.001", "dt_s = 0.001\nsolver = \"rk4\"")
    });
    assert!(bad.to_string().contains("simulation.solver"), "{bad}");
}

#[test]
fn whole_sample_lag_without_refinement() {
    let spec = SyntheticSpec::example();
    let dir = temp_dir("whole");
    let mut files = example_files();
    files[0].1 = files[0].1.replace("subsample = true", "subsample = false");
    write_set(&dir, &files);
    let set = measured::load(&dir).unwrap();
    let c = measured::compare(&set).unwrap();
    assert!(!c.lag.subsample);
    assert_eq!(c.lag.lag_samples.fract(), 0.0, "{}", c.lag.lag_samples);
    assert!(
        (c.lag.lag_s - spec.lag_s).abs() <= set.dt_s,
        "{}",
        c.lag.lag_s
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_committed_example_is_what_the_generator_makes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/measured-bmp2-synthetic");
    for (name, made) in example_files() {
        let committed = std::fs::read_to_string(dir.join(&name)).unwrap();
        if name == "manifest.toml" {
            assert_eq!(
                committed, made,
                "{name}: regenerate with the example program"
            );
            continue;
        }
        // CSV: the same rows and, number by number, the same values to the
        // printed digits (the last may differ across machines' floating point).
        let (a, b): (Vec<&str>, Vec<&str>) = (committed.lines().collect(), made.lines().collect());
        assert_eq!(a.len(), b.len(), "{name}");
        for (la, lb) in a.iter().zip(&b) {
            if la.starts_with('#') || la.starts_with(|c: char| c.is_alphabetic()) {
                assert_eq!(la, lb, "{name}");
                continue;
            }
            for (x, y) in la.split(',').zip(lb.split(',')) {
                let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
                assert!(
                    (x - y).abs() <= 2e-6 * (1.0 + x.abs()),
                    "{name}: {la} vs {lb}"
                );
            }
        }
    }
}

/// Write the example set with `edit` applied to file `file`, load it, and
/// return the error.
fn broken(tag: &str, file: &str, edit: impl Fn(&str) -> String) -> InputError {
    let dir = temp_dir(tag);
    let mut files = example_files();
    for (name, text) in &mut files {
        if name == file {
            *text = edit(text);
        }
    }
    write_set(&dir, &files);
    let e = measured::load(&dir).expect_err("must be refused");
    std::fs::remove_dir_all(&dir).unwrap();
    e
}

/// An edit of a file's text.
type Edit = Box<dyn Fn(&str) -> String>;

fn parts(e: &InputError) -> (String, String, usize) {
    match e {
        InputError::Invalid {
            file, path, line, ..
        } => (file.clone(), path.clone(), *line),
        InputError::Io { file, .. } => (file.clone(), String::new(), 0),
    }
}

#[test]
fn bad_manifests_name_file_field_and_line() {
    let cases: Vec<(&str, Edit, &str, &str)> = vec![
        (
            "unknown-field",
            Box::new(|t: &str| t.replace("synthetic = true", "synthetic = true\ncolour = \"red\"")),
            "(document)",
            "unknown field `colour`",
        ),
        (
            "unit-quantity",
            Box::new(|t: &str| t.replacen("unit = \"g\"", "unit = \"deg/s\"", 1)),
            "channels[0].unit",
            "is an angular rate, but location `accel_hull_cg` is an acceleration",
        ),
        (
            "unknown-unit",
            Box::new(|t: &str| t.replacen("unit = \"g\"", "unit = \"furlong\"", 1)),
            "channels[0].unit",
            "unknown unit",
        ),
        (
            "location",
            Box::new(|t: &str| {
                t.replacen(
                    "location = \"accel_hull_cg\"",
                    "location = \"accel_turret\"",
                    1,
                )
            }),
            "channels[0].location",
            "not a channel of the simulation",
        ),
        (
            "indicator-location",
            Box::new(|t: &str| {
                t.replacen(
                    "location = \"accel_hull_cg\"",
                    "location = \"lift_off_L1\"",
                    1,
                )
            }),
            "channels[0].location",
            "`lift_off_L1` is not a channel of the simulation of",
        ),
        (
            "missing-file",
            Box::new(|t: &str| {
                t.replacen("file = \"accelerations.csv\"", "file = \"nowhere.csv\"", 1)
            }),
            "channels[0].file",
            "cannot read",
        ),
        (
            "no-timing",
            Box::new(|t: &str| t.replacen("time_column = \"time_s\"\n", "", 1)),
            "channels[0].name",
            "needs time_column",
        ),
        (
            "speed",
            Box::new(|t: &str| t.replace("speed_kmh = 15.0", "speed_kmh = -15.0")),
            "conditions.speed_kmh",
            "must be positive",
        ),
        (
            "band",
            Box::new(|t: &str| t.replace("remove_mean = true", "band_pass_hz = [20.0, 1.0]")),
            "conditioning.band_pass_hz",
            "0 < low < high",
        ),
        (
            "calibration",
            Box::new(|t: &str| {
                t.replace(
                    "strain_calibration = \"14028@48.32\"",
                    "strain_calibration = \"14028\"",
                )
            }),
            "conditions.strain_calibration",
            "LOAD_N@STRAIN_UE",
        ),
        (
            "align-channel",
            Box::new(|t: &str| t.replace("channel = \"hull_cg\"", "channel = \"nose\"")),
            "alignment.channel",
            "no channel is called `nose`",
        ),
        (
            "course",
            Box::new(|t: &str| t.replace("course = \"apg-bumps\"", "course = \"moon\"")),
            "conditions.course",
            "neither an embedded course",
        ),
    ];
    for (tag, edit, path_want, reason_want) in cases {
        let e = broken(tag, "manifest.toml", edit);
        let (file, path, line) = parts(&e);
        let msg = e.to_string();
        assert!(file.ends_with("manifest.toml"), "{tag}: {msg}");
        if tag == "unknown-field" {
            assert!(msg.contains(reason_want), "{tag}: {msg}");
        } else {
            assert_eq!(path, path_want, "{tag}: {msg}");
            assert!(msg.contains(reason_want), "{tag}: {msg}");
        }
        assert!(line >= 1, "{tag}: {msg}");
    }
}

#[test]
fn bad_csv_files_name_file_column_and_row() {
    // Rows: line 1 comment, line 2 header, data from line 3; row k at line k + 3.
    let row = |t: &str, k: usize| t.lines().nth(k + 2).unwrap().to_string();
    let cases: Vec<(&str, Edit, &str, usize, &str)> = vec![
        (
            "column",
            Box::new(|t: &str| t.replacen("hull_cg", "hull_xx", 1)),
            "column `hull_cg`",
            2,
            "no such column",
        ),
        (
            "non-finite",
            Box::new(move |t: &str| {
                let r = row(t, 100);
                let mut cells: Vec<&str> = r.split(',').collect();
                cells[1] = "NaN";
                t.replacen(&r, &cells.join(","), 1)
            }),
            "column `hull_cg`",
            103,
            "not finite",
        ),
        (
            "unparsable",
            Box::new(move |t: &str| {
                let r = row(t, 7);
                let mut cells: Vec<&str> = r.split(',').collect();
                cells[2] = "1.2.3";
                t.replacen(&r, &cells.join(","), 1)
            }),
            "column `hull_station1`",
            10,
            "is not a number",
        ),
        (
            "non-monotonic",
            Box::new(move |t: &str| {
                let r = row(t, 50);
                let mut cells: Vec<&str> = r.split(',').collect();
                cells[0] = "0.100";
                t.replacen(&r, &cells.join(","), 1)
            }),
            "column `time_s`",
            53,
            "time is not increasing",
        ),
        (
            "non-uniform",
            Box::new(move |t: &str| {
                let r = row(t, 50);
                let mut cells: Vec<&str> = r.split(',').collect();
                cells[0] = "0.2515";
                t.replacen(&r, &cells.join(","), 1)
            }),
            "column `time_s`",
            53,
            "not uniformly sampled",
        ),
        (
            "too-few",
            Box::new(|t: &str| t.lines().take(40).collect::<Vec<_>>().join("\n")),
            "column `hull_cg`",
            40,
            "too few",
        ),
    ];
    for (tag, edit, path_want, line_want, reason_want) in cases {
        let e = broken(tag, "accelerations.csv", edit);
        let (file, path, line) = parts(&e);
        let msg = e.to_string();
        assert!(file.ends_with("accelerations.csv"), "{tag}: {msg}");
        assert_eq!(path, path_want, "{tag}: {msg}");
        assert_eq!(line, line_want, "{tag}: {msg}");
        assert!(msg.contains(reason_want), "{tag}: {msg}");
    }
}

#[test]
fn non_uniform_time_is_resampled_when_allowed() {
    let dir = temp_dir("resample");
    let mut files = example_files();
    // Jitter every time stamp by ±2 ms (40 % of the 5 ms step), deterministically.
    let csv = &mut files
        .iter_mut()
        .find(|(n, _)| n == "accelerations.csv")
        .unwrap()
        .1;
    let mut out = String::new();
    for (i, line) in csv.lines().enumerate() {
        if i >= 2 {
            let (t, rest) = line.split_once(',').unwrap();
            let t: f64 = t.parse().unwrap();
            let jitter = if i % 2 == 0 { 0.002 } else { -0.002 };
            let t = if i == 2 { t } else { t + jitter };
            out.push_str(&format!("{t:.4},{rest}\n"));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    *csv = out;
    write_set(&dir, &files);
    let e = measured::load(&dir).expect_err("non-uniform refused by default");
    assert!(e.to_string().contains("resample_nonuniform"), "{e}");
    let m = &mut files[0].1;
    *m = m.replace(
        "remove_mean = true",
        "remove_mean = true\nresample_nonuniform = true",
    );
    write_set(&dir, &files);
    let set = measured::load(&dir).unwrap();
    let c = measured::compare(&set).unwrap();
    assert_eq!(
        c.resampled_nonuniform,
        vec!["hull_cg", "hull_station1", "seat"]
    );
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    // A common rate below the record's is said.
    let m = &mut files[0].1;
    *m = m.replace("dt_s = 0.001", "dt_s = 0.01");
    write_set(&dir, &files);
    let c = measured::compare(&measured::load(&dir).unwrap()).unwrap();
    assert!(
        c.warnings
            .iter()
            .any(|w| w.contains("no anti-alias filter")),
        "{:?}",
        c.warnings
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn records_outside_the_run_are_refused_with_a_reason() {
    let dir = temp_dir("overlap");
    let mut files = example_files();
    let m = &mut files[0].1;
    *m = m.replace(
        "method = \"xcorr\"\nchannel = \"hull_cg\"\nmax_lag_s = 10.0\nsubsample = true",
        "method = \"offset\"\noffset_s = 500.0",
    );
    *m = m.replace("dt_s = 0.001", "dt_s = 0.001\nduration_s = 30.0");
    write_set(&dir, &files);
    let set = measured::load(&dir).unwrap();
    let e = measured::compare(&set).unwrap_err();
    assert!(matches!(e, MeasuredError::Alignment(_)), "{e}");
    assert!(e.to_string().contains("overlap"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

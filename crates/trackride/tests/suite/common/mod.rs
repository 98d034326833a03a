//! Helpers shared by the engine tests: courses and vehicle variants
//! written as TOML text, one-call runs, and channel comparisons; test
//! vehicles as TOML ([`spec`]); canonical models with exact answers
//! ([`models`]).

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

pub mod models;
pub mod spec;

use trackride::sim::{self, Channel, ChannelKind, Response, RunSettings, Solver, Tolerances};
use trackride::terrain::Course;
use trackride::vehicle::BMP2_TOML;
use trackride::{Model, Vehicle};

/// A `[sine]` course with a raised-cosine fade of `fade_m` at both ends, so
/// the profile leaves the flat run-in with zero slope and curvature.
pub fn faded_sine(
    length_m: f64,
    run_in_m: f64,
    wavelength_m: f64,
    amplitude_m: f64,
    fade_m: f64,
) -> Course {
    let text = format!(
        "name = \"faded sine\"\nlength_m = {length_m:?}\nrun_in_m = {run_in_m:?}\n\
         [sine]\nwavelength_m = {wavelength_m:?}\namplitude_m = {amplitude_m:?}\nfade_m = {fade_m:?}\n"
    );
    Course::from_toml_str(&text, "faded-sine.toml", None).expect("valid test course")
}

/// A course from TOML text.
pub fn course(text: &str) -> Course {
    Course::from_toml_str(text, "test-course.toml", None).expect("valid test course")
}

/// The BMP-II file with every `(from, to)` replacement applied; each `from`
/// must occur exactly `count` times, so an edit cannot silently miss.
pub fn bmp2_edited(edits: &[(&str, &str, usize)]) -> Vehicle {
    let mut text = BMP2_TOML.to_string();
    for &(from, to, count) in edits {
        assert_eq!(
            text.matches(from).count(),
            count,
            "`{from}` should occur {count} times in the BMP-II file"
        );
        text = text.replace(from, to);
    }
    Vehicle::from_toml_str(&text, "bmp2-edited.toml").expect("edited BMP-II file is valid")
}

/// Tight error control for agreement tests: the solver's own error is then
/// about 2e-9 of every channel's range (measured against rtol 1e-12 on the
/// BMP-II over a faded sine), 500 times below the 1e-6 agreement asked of it.
pub const TIGHT: Tolerances = Tolerances {
    rtol: 1e-10,
    atol: 1e-13,
    h_max_s: 5e-3,
};

/// Run `simulate` and insist that it produced every sample.
pub fn run(
    vehicle: &Vehicle,
    model: &Model,
    course: &Course,
    speed_mps: f64,
    duration_s: f64,
    dt_s: f64,
    solver: Solver,
) -> Response {
    let settings = RunSettings {
        speed_mps,
        duration_s,
        dt_s,
        solver,
    };
    let r = sim::simulate(vehicle, model, course, &settings, &mut |_| {})
        .unwrap_or_else(|e| panic!("simulate failed: {e}"));
    let n = (duration_s / dt_s).round() as usize + 1;
    assert_eq!(r.time_s.len(), n, "incomplete run: {:?}", r.warnings);
    for c in &r.channels {
        assert_eq!(c.data.len(), n, "channel {}", c.name);
    }
    r
}

/// Largest absolute value.
pub fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The channel `name` of `r`.
pub fn data<'a>(r: &'a Response, name: &str) -> &'a [f64] {
    &r.channel(name)
        .unwrap_or_else(|| panic!("no channel {name}"))
        .data
}

/// Error of channel `a` against the reference `b` sampled every `stride`
/// samples (b on a grid `stride` times finer): `max |a − b| / max |b|`
/// (absolute when b is identically zero).
pub fn relative_error(a: &Channel, b: &Channel, stride: usize) -> f64 {
    assert_eq!(a.name, b.name);
    assert_eq!((a.data.len() - 1) * stride + 1, b.data.len(), "{}", a.name);
    let mut diff = 0.0_f64;
    let mut scale = 0.0_f64;
    for (k, &x) in a.data.iter().enumerate() {
        let y = b.data[k * stride];
        diff = diff.max((x - y).abs());
        scale = scale.max(y.abs());
    }
    if scale > 0.0 { diff / scale } else { diff }
}

/// The worst `(relative error, channel name)` over every non-state channel.
pub fn worst_relative_error(a: &Response, b: &Response, stride: usize) -> (f64, String) {
    assert_eq!(a.channels.len(), b.channels.len());
    let mut worst = (0.0, String::new());
    for (ca, cb) in a.channels.iter().zip(&b.channels) {
        if ca.kind == ChannelKind::State {
            continue;
        }
        let e = relative_error(ca, cb, stride);
        if e > worst.0 {
            worst = (e, ca.name.clone());
        }
    }
    worst
}

/// Least-squares `x_k ≈ A sin ω t_k + B cos ω t_k`: the coefficients
/// `(A, B)` (normal equations of the two-column fit).
pub fn sine_fit(t: &[f64], x: &[f64], omega: f64) -> (f64, f64) {
    let (mut ss, mut sc, mut cc, mut xs, mut xc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (ti, xi) in t.iter().zip(x) {
        let (s, c) = (omega * ti).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        xs += xi * s;
        xc += xi * c;
    }
    let det = ss * cc - sc * sc;
    ((xs * cc - xc * sc) / det, (xc * ss - xs * sc) / det)
}

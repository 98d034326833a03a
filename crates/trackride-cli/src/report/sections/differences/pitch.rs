//! The pitch rates on the sine: the wheelbase delay and the unit of the
//! paper's rate tables, with the diagnostic tables and figures.

use anyhow::Result;
use trackride::paper::{self, Location, Rotation};
use trackride::sim::ChannelKind;
use trackride::study::differences::{PitchRates, RateUnit};
use trackride::study::{RunKind, Study, TrackKey};

use super::{Diff, Rendered, Row, Values};
use crate::render::Source;
use crate::render::plots::{HLine, Series, XyPlot, decimate_shown};
use crate::report::html::{Cell, Figure, Table};

/// A rate of the engine (rad/s) in deg/s, as shown beside the paper's tables.
fn deg_s(rad_s: f64) -> f64 {
    ChannelKind::AngularRate.to_display(rad_s)
}

/// The words of a reading: (the model's road input, the paper's unit).
fn reading_words(run: RunKind, unit: RateUnit) -> (&'static str, &'static str) {
    let input = match run {
        RunKind::Undelayed => "no wheelbase delay (undelayed diagnostic)",
        RunKind::Linear | RunKind::Nonlinear => "the wheelbase delay",
    };
    let unit = match unit {
        RateUnit::DegPerS => "deg/s, as printed",
        RateUnit::RadPerS => "rad/s",
    };
    (input, unit)
}

fn diagnostic_table(p: &PitchRates) -> Table {
    let mut diag = Table::new(
        "diagnostic_undelayed",
        "Diagnostic: the sinusoidal track with and without the wheelbase delay, beside the paper's Tables 7 and 8 (as printed)",
        &[
            "quantity",
            "unit",
            "paper exp.",
            "paper sim.",
            "trackride linear, delayed",
            "trackride linear, undelayed",
            "delayed ÷ paper sim.",
            "undelayed ÷ paper sim.",
        ],
    )
    .with_sources(&[
        None,
        None,
        Some(Source::PaperExperimental),
        Some(Source::PaperSimulated),
        Some(Source::Linear),
        Some(Source::Undelayed),
        None,
        None,
    ]);
    for r in &p.accelerations {
        let label = match r.location {
            Location::WheelStation(k) => format!("p-p acceleration, wheel station {k}"),
            Location::DriverSeat => "p-p acceleration, driver seat".into(),
            Location::HullCg => "p-p acceleration, hull CG".into(),
        };
        let (d, u) = (r.delayed_pp, r.undelayed_pp);
        diag.row(vec![
            Cell::text(label),
            Cell::text("m/s² (paper as printed)"),
            Cell::Num(r.experimental_pp, 2),
            Cell::Num(r.simulated_pp, 2),
            Cell::opt(d, 3),
            Cell::opt(u, 3),
            Cell::opt(d.map(|d| d / r.simulated_pp), 2),
            Cell::opt(u.map(|u| u / r.simulated_pp), 2),
        ]);
    }
    for r in &p.rates {
        let label = match r.rotation {
            Rotation::Roll => "p-p roll rate",
            Rotation::Pitch => "p-p pitch rate",
        };
        let (d, u) = (r.delayed_pp.map(deg_s), r.undelayed_pp.map(deg_s));
        diag.row(vec![
            Cell::text(label),
            Cell::text("deg/s"),
            Cell::Num(r.experimental_pp_deg_s, 2),
            Cell::Num(r.simulated_pp_deg_s, 2),
            Cell::opt(d, 3),
            Cell::opt(u, 3),
            Cell::opt(d.map(|d| d / r.simulated_pp_deg_s), 2),
            Cell::opt(u.map(|u| u / r.simulated_pp_deg_s), 2),
        ]);
    }
    diag.row(vec![
        Cell::text("accelerations: typical factor to the paper's simulated values (geometric mean of |ln ratio|)"),
        Cell::text("dimensionless"),
        Cell::Blank,
        Cell::Blank,
        Cell::opt(p.acceleration_factor_delayed, 2),
        Cell::opt(p.acceleration_factor_undelayed, 2),
        Cell::Blank,
        Cell::Blank,
    ]);
    diag
}

fn readings_table(p: &PitchRates) -> Table {
    let mut rt = Table::new(
        "diagnostic_rates",
        "Which reading explains the paper's rate tables: typical factor between trackride linear and the paper's four numbers (exp./sim., p-p/RMS) per rotation",
        &[
            "trackride road input",
            "paper's rate unit read as",
            "sine pitch (Table 8)",
            "sine roll (Table 8)",
            "APG pitch (Table 10)",
            "APG roll (Table 10)",
        ],
    );
    for r in &p.readings {
        let (input, unit) = reading_words(r.run, r.paper_read_as);
        rt.row(vec![
            Cell::text(input),
            Cell::text(unit),
            Cell::opt(r.sine_pitch, 2),
            Cell::opt(r.sine_roll, 2),
            Cell::opt(r.apg_pitch, 2),
            Cell::opt(r.apg_roll, 2),
        ]);
    }
    rt.note("A factor of 1 is a perfect match; 2 means typically a factor of two off either way. The APG columns use the stand-in course.");
    rt
}

/// Which reading fits best, in words (empty when none could be computed).
fn verdict(p: &PitchRates) -> String {
    let Some((i, f)) = p.best_pitch else {
        return String::new();
    };
    let r = &p.readings[i];
    let (input, unit) = reading_words(r.run, r.paper_read_as);
    let mut v = format!(
        "Of the four readings (the table below), the paper's sine pitch rates are best explained by trackride with {input} and the paper's unit read as {unit}: \
         a typical factor of {f:.2}."
    );
    if let Some((j, g)) = p.best_roll {
        let r = &p.readings[j];
        let (input, unit) = reading_words(r.run, r.paper_read_as);
        v.push_str(&format!(
            " Its sine roll rates are closest to trackride with {input} read as {unit} (factor {g:.2}); on an in-phase sine the model's roll comes only from \
             the left/right stagger and the seat offset."
        ));
    }
    v
}

fn explanation(p: &PitchRates) -> String {
    let best = p.best_pitch.map(|(i, _)| &p.readings[i]);
    match best.map(|r| (r.run, r.paper_read_as)) {
        Some((_, RateUnit::RadPerS)) => "A 7 m sine under a 3.5 m wheelbase is close to the worst case for pitch, and a model that delays the rear wheels' input by (x_front − x_i)/v, \
                              as docs/model.md §4.3 requires, pitches at tens of degrees per second. Taking the delay away does not bring it down to the paper's ~1 deg/s: the stations \
                              are not symmetric about the CG, so bounce still drives pitch, and the hull accelerations grow. What fits all four of the paper's sine pitch numbers \
                              is reading them as rad/s: the rate gyro's pitch output was most likely tabulated in rad/s under a deg/s heading, as the acceleration tables \
                              carry m/s² under a g heading. trackride keeps the physical delay and prints the paper's numbers as published."
            .to_string(),
        Some((RunKind::Undelayed, RateUnit::DegPerS)) => "Without the wheelbase delay the model reproduces the paper's small pitch rates best: the paper's Simulink model most likely fed one road signal to every station. \
                    trackride keeps the physical delay and shows the undelayed run as a diagnostic."
            .to_string(),
        _ => "The delayed model, read as printed, fits the paper's pitch rates best.".to_string(),
    }
}

fn evidence(s: &Study, p: &PitchRates) -> (Vec<String>, Vec<Row>) {
    // The paper's numbers read as rad/s, shown in deg/s.
    let deg_per_rad = deg_s(1.0);
    let (wheelbase, lambda, phase_deg) = (p.wheelbase_m, p.wavelength_m, p.phase_deg);
    let pitch_mode_hz = p.pitch_mode_hz;
    let mut ev = vec![format!(
        "The left stations span {wheelbase:.3} m, {:.2} of the {lambda} m wavelength: the front and rear wheels meet the sine {phase_deg:.0}° apart, \
         so the course drives pitch hard at {:.3} Hz, below the {pitch_mode_hz:.3} Hz pitch mode.",
        wheelbase / lambda,
        s.speed_mps / lambda,
    )];
    let mut rows = Vec::new();
    if let Some(x) = &p.pitch {
        let pr = &x.paper;
        let (d, n, u) = (
            deg_s(x.delayed_pp),
            deg_s(x.nonlinear_pp),
            deg_s(x.undelayed_pp),
        );
        ev.push(format!(
            "Pitch rate peak-to-peak: trackride with the delay {d:.2} deg/s linear and {n:.2} deg/s nonlinear ({:.0} times the paper's simulated {:.2} deg/s); \
             without the delay {u:.3} deg/s ({:.1} times); the paper measured {:.2}.",
            d / pr.simulated_pp_deg_s,
            pr.simulated_pp_deg_s,
            u / pr.simulated_pp_deg_s,
            pr.experimental_pp_deg_s
        ));
        ev.push(format!(
            "Read as rad/s the paper's pitch numbers are {:.1} deg/s measured and {:.1} deg/s simulated peak-to-peak, {:.1} and {:.1} deg/s RMS; \
             trackride with the delay gives {d:.1} (linear) and {n:.1} (nonlinear) peak-to-peak, {:.1} and {:.1} RMS.",
            pr.experimental_pp_deg_s * deg_per_rad,
            pr.simulated_pp_deg_s * deg_per_rad,
            pr.experimental_rms_deg_s * deg_per_rad,
            pr.simulated_rms_deg_s * deg_per_rad,
            deg_s(x.delayed_rms),
            deg_s(x.nonlinear_rms)
        ));
        rows.push(Row::new(
            "pitch rate, sine",
            "p-p pitch rate with the wheelbase delay vs paper sim. (as printed)",
            d,
            pr.simulated_pp_deg_s,
            2,
            "deg/s",
        ));
        rows.push(Row::new(
            "pitch rate, sine",
            "p-p pitch rate without the delay vs paper sim. (as printed)",
            u,
            pr.simulated_pp_deg_s,
            3,
            "deg/s",
        ));
        rows.push(Row::new(
            "pitch rate, sine",
            "p-p pitch rate with the delay vs paper sim. read as rad/s",
            d,
            pr.simulated_pp_deg_s * deg_per_rad,
            2,
            "deg/s",
        ));
    }
    if let (Some(d), Some(u)) = (
        p.acceleration_factor_delayed,
        p.acceleration_factor_undelayed,
    ) {
        ev.push(format!(
            "Without the delay every station rises and falls together, so the hull bounces harder: over Table 7 the undelayed run is a typical factor {u:.2} from the paper's simulated \
             accelerations, the delayed run {d:.2}."
        ));
    }
    (ev, rows)
}

/// ± half of the paper's peak-to-peak pitch rates (measured, simulated) as
/// dashed lines, each number multiplied by `scale`.
fn paper_bands(plot: &mut XyPlot, pr: &paper::RateRow, scale: f64, reading: &str) {
    for (src, pp) in [
        (Source::PaperExperimental, pr.experimental_pp_deg_s),
        (Source::PaperSimulated, pr.simulated_pp_deg_s),
    ] {
        for (sign, label) in [
            (1.0, format!("{}: ± half its p-p {reading}", src.label())),
            (-1.0, String::new()),
        ] {
            plot.hlines.push(HLine {
                label,
                color: src.color(),
                y: sign * pp * scale / 2.0,
                dashed: true,
            });
        }
    }
}

fn figures(s: &Study, p: &PitchRates) -> Result<Vec<Figure>> {
    let sine = s.track(TrackKey::Sine);
    let mut plot = XyPlot::new(
        "plot-diagnostic-pitch",
        "Sine pitch rate: the paper's numbers read as rad/s",
        "time [s]",
        "pitch rate [deg/s]",
    );
    for kind in [RunKind::Linear, RunKind::Nonlinear] {
        let r = sine.run(kind);
        if let Some(c) = r.response.channel("pitch_rate") {
            plot.series.push(
                Series::of(
                    Source::from(kind),
                    decimate_shown(&r.response.time_s, &c.data, c.kind, 1400),
                )
                .width(if kind == RunKind::Linear { 2 } else { 1 }),
            );
        }
    }
    if let Some(pr) = &p.paper_pitch {
        paper_bands(&mut plot, pr, deg_s(1.0), "read as rad/s");
    }
    let mut q = XyPlot::new(
        "plot-diagnostic-pitch-undelayed",
        "Sine pitch rate without the delay: the paper as printed",
        "time [s]",
        "pitch rate [deg/s]",
    );
    let und = sine.run(RunKind::Undelayed);
    if let Some(c) = und.response.channel("pitch_rate") {
        q.series.push(Series::of(
            Source::Undelayed,
            decimate_shown(&und.response.time_s, &c.data, c.kind, 1400),
        ));
    }
    if let Some(pr) = &p.paper_pitch {
        paper_bands(&mut q, pr, 1.0, "as printed (deg/s)");
    }
    Ok(vec![
        Figure {
            svg: plot.render()?,
            caption: "Pitch rate with the wheelbase delay (linear and nonlinear), beside the paper's Table 8 peak-to-peak read as rad/s (± bands).".into(),
        },
        Figure {
            svg: q.render()?,
            caption: "The undelayed diagnostic run, beside the paper's Table 8 peak-to-peak as printed in deg/s (± bands).".into(),
        },
    ])
}

/// The pitch rates on the sine.
///
/// # Errors
/// When a figure cannot be drawn.
pub(super) fn pitch_rates<'a>(s: &Study, p: &'a PitchRates) -> Result<Rendered<'a>> {
    let (mut ev, rows) = evidence(s, p);
    ev.push(verdict(p));
    let lambda = p.wavelength_m;
    let diff = Diff {
        id: "pitch_rates_sine",
        title: match (&p.paper_pitch, p.delayed_pitch_pp.map(deg_s)) {
            (Some(pr), Some(d)) => format!(
                "Pitch rates on the {lambda} m sine: trackride {d:.0} deg/s peak-to-peak, the paper {:.2} \"deg/s\"",
                pr.simulated_pp_deg_s
            ),
            _ => "Pitch rates on the sine".into(),
        },
        evidence: ev,
        explanation: explanation(p),
        values: Values::PitchRates(p),
    };
    Ok(Rendered {
        diff,
        rows,
        tables: vec![diagnostic_table(p), readings_table(p)],
        figures: figures(s, p)?,
    })
}

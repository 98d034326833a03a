//! A measurement set against its simulation, as text and table data: the
//! `compare` command prints it, the report's experiment section renders it.

use trackride::measured::{self, Alignment, Comparison, MeasurementSet};

use crate::render::grouped;
use crate::table::{Align, Table};

/// One cell of a comparison table.
#[derive(Clone, Debug, PartialEq)]
pub enum Val {
    /// Text.
    Text(String),
    /// A number with this many decimals.
    Num(f64, usize),
    /// A signed percentage.
    Pct(f64),
}

impl Val {
    /// The cell as text: an undefined (non-finite) number or percentage is "—".
    fn render(&self) -> String {
        match self {
            Val::Text(s) => s.clone(),
            Val::Num(v, d) if v.is_finite() => grouped(*v, *d),
            Val::Pct(p) if p.is_finite() => format!("{p:+.1} %"),
            Val::Num(..) | Val::Pct(_) => "—".into(),
        }
    }
}

/// Error `100 (sim − meas) / meas` %, NaN (shown "—") when `meas` is zero
/// or not finite.
fn error_pct(sim: f64, meas: f64) -> f64 {
    100.0 * (measured::compare::ratio(sim, meas, !meas.is_finite()) - 1.0)
}

/// A comparison table: id (CSV file stem), caption, header, rows.
pub struct TableData {
    /// File stem and anchor.
    pub id: &'static str,
    /// Caption.
    pub caption: String,
    /// Column headers.
    pub header: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<Val>>,
}

impl TableData {
    /// Plain-text rendering (first two columns left-aligned).
    pub fn render(&self) -> String {
        let header: Vec<&str> = self.header.iter().map(String::as_str).collect();
        let align: Vec<Align> = (0..header.len())
            .map(|j| if j < 2 { Align::Left } else { Align::Right })
            .collect();
        let mut t = Table::new(&header, &align);
        for r in &self.rows {
            t.row(r.iter().map(Val::render).collect());
        }
        format!("{}\n{}", self.caption, t.render())
    }
}

/// Decimals for values of a unit.
fn decimals(unit: &str) -> usize {
    match unit {
        "N" => 0,
        "deg/s" => 2,
        _ => 3,
    }
}

/// The comparison tables: channels (Tables 7–10), transmissibility
/// (Tables 11–12) when both ends were measured, road loads when a force or
/// strain channel was.
pub fn tables(c: &Comparison) -> Vec<TableData> {
    let mut out = vec![channel_table(c)];
    if !c.transmissibility.is_empty() {
        out.push(transmissibility_table(c));
    }
    if !c.loads.is_empty() {
        out.push(road_load_table(c));
    }
    out
}

/// Measured vs simulated per channel (Tables 7–10).
fn channel_table(c: &Comparison) -> TableData {
    let mut rows = Vec::new();
    for ch in &c.channels {
        // Shown in the display unit (an angular rate in deg/s).
        let (unit, s) = (ch.kind.display_unit(), ch.kind.display_scale());
        let (m, sim) = (ch.measured_stats.scaled(s), ch.simulated_stats.scaled(s));
        let d = decimals(unit);
        rows.push(vec![
            Val::Text(ch.name.clone()),
            Val::Text(ch.location.clone()),
            Val::Text(unit.into()),
            Val::Num(m.peak_to_peak, d),
            Val::Num(m.rms, d),
            Val::Num(sim.peak_to_peak, d),
            Val::Num(sim.rms, d),
            Val::Num(ch.pp_ratio(), 3),
            Val::Pct(ch.pp_error_pct()),
            Val::Num(ch.rms_ratio(), 3),
            Val::Pct(ch.rms_error_pct()),
            Val::Num(ch.gain, 3),
            Val::Num(ch.correlation, 3),
            Val::Num(ch.measured_dominant_hz, 3),
            Val::Num(ch.simulated_dominant_hz, 3),
        ]);
    }
    TableData {
        id: "experiment_channels",
        caption: "Measured vs simulated per channel (layout of Tables 7–10; ratio and error are simulated relative to measured)".into(),
        header: [
            "channel",
            "location",
            "unit",
            "measured p-p",
            "measured RMS",
            "simulated p-p",
            "simulated RMS",
            "p-p sim/meas",
            "p-p error",
            "RMS sim/meas",
            "RMS error",
            "gain meas/sim",
            "correlation",
            "dominant Hz meas",
            "dominant Hz sim",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// Transmissibility from measured pairs beside the model's (Tables 11–12).
fn transmissibility_table(c: &Comparison) -> TableData {
    let rows = c
        .transmissibility
        .iter()
        .map(|t| {
            vec![
                Val::Text(t.label.clone()),
                Val::Text(format!("{} → {}", t.input, t.output)),
                Val::Num(t.measured_pp_ratio, 3),
                Val::Num(t.simulated_pp_ratio, 3),
                Val::Pct(error_pct(t.simulated_pp_ratio, t.measured_pp_ratio)),
                Val::Num(t.frequency_hz, 3),
                Val::Num(t.measured_h1, 3),
                Val::Num(t.measured_coherence, 3),
                Val::Num(t.simulated_h1, 3),
                Val::Num(t.simulated_coherence, 3),
                t.model_frf
                    .map_or(Val::Text("—".into()), |h| Val::Num(h, 3)),
            ]
        })
        .collect();
    TableData {
        id: "experiment_transmissibility",
        caption: "Transmissibility from measured pairs beside the model's (Tables 11–12: peak-to-peak ratio; H1 = S_xy/S_xx and coherence at the measured input's dominant frequency; the linear model's |H_out/H_in| there from the state space, sinusoidal road, tracks in phase)".into(),
        header: [
            "path",
            "channels",
            "p-p ratio meas",
            "p-p ratio sim",
            "error",
            "at Hz",
            "|H1| meas",
            "coherence meas",
            "|H1| sim",
            "coherence sim",
            "|H| model FRF",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// Road loads: measured (strain via the calibration) beside the simulated force.
fn road_load_table(c: &Comparison) -> TableData {
    let rows = c
        .loads
        .iter()
        .map(|l| {
            vec![
                Val::Text(l.name.clone()),
                Val::Text(l.location.clone()),
                Val::Text(
                    if l.from_strain {
                        "strain × calibration"
                    } else {
                        "force"
                    }
                    .into(),
                ),
                l.measured_max_ue
                    .map_or(Val::Text("—".into()), |u| Val::Num(u, 2)),
                Val::Num(l.measured_max_n, 0),
                Val::Num(l.simulated_max_n, 0),
                Val::Pct(error_pct(l.simulated_max_n, l.measured_max_n)),
                Val::Num(l.measured_pp_n, 0),
                Val::Num(l.simulated_pp_n, 0),
            ]
        })
        .collect();
    TableData {
        id: "experiment_road_loads",
        caption: "Road loads: measured (strain via the calibration) beside the simulated suspension force, static load included, unfiltered".into(),
        header: [
            "channel",
            "location",
            "measured as",
            "max strain µm/m",
            "max load meas N",
            "max force sim N",
            "error",
            "p-p meas N",
            "p-p sim N",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    }
}

/// How the record was aligned, in words.
pub fn alignment_text(set: &MeasurementSet, c: &Comparison) -> String {
    let lag = &c.lag;
    let how = match (&set.alignment, &lag.correlated) {
        (
            Alignment::CrossCorrelation {
                channel, max_lag_s, ..
            },
            Some((_, rho)),
        ) => format!(
            "cross-correlation (FFT) of `{channel}` with its simulated channel within ±{max_lag_s} s, peak ρ = {rho:.3}{}{}",
            if lag.subsample {
                ", refined by a parabola to a fraction of a sample"
            } else {
                ", whole samples"
            },
            if lag.suspect.is_some() {
                "; DOUBTFUL, see the warning"
            } else {
                ""
            }
        ),
        _ => "given offset".to_string(),
    };
    format!(
        "lag {:.4} s = {:.1} samples at {} Hz ({how}); measured time = simulated time + lag",
        lag.lag_s, lag.lag_samples, c.fs_hz
    )
}

/// Conditioning, in words.
pub fn conditioning_text(c: &Comparison) -> String {
    let mut parts = vec![format!(
        "resampled to {} Hz by linear interpolation",
        c.fs_hz
    )];
    if c.remove_mean {
        parts.push("mean removed".into());
    }
    match c.band_pass_hz {
        Some((lo, hi)) => parts.push(format!(
            "zero-phase Butterworth band-pass {lo}–{hi} Hz (2nd-order high- and low-pass, forward and backward)"
        )),
        None => parts.push("no band-pass".into()),
    }
    if !c.resampled_nonuniform.is_empty() {
        parts.push(format!(
            "non-uniform time steps resampled: {}",
            c.resampled_nonuniform.join(", ")
        ));
    }
    parts.join("; ")
}

/// The header lines of the text output (also the report's introduction).
pub fn summary_lines(set: &MeasurementSet, c: &Comparison) -> Vec<String> {
    let mut l = vec![format!("Measured vs simulated: {}", set.manifest_file)];
    if set.synthetic {
        l.push("SYNTHETIC set (made from a simulation, not measured)".into());
    }
    if !set.description.is_empty() {
        l.push(set.description.clone());
    }
    l.push(format!(
        "test: {} ({}) on {} at {} km/h; simulated {:.2} s with the {} solver at {} Hz",
        set.vehicle.name,
        set.vehicle_label,
        set.course.name,
        grouped(set.speed_kmh, 1),
        c.response.time_s.last().copied().unwrap_or(0.0),
        c.response.solver.name(),
        c.fs_hz
    ));
    for r in &set.records {
        l.push(format!(
            "  {}: {} column `{}` [{}] → {}, {} samples at {:.1} Hz",
            r.name,
            r.file,
            r.column,
            r.unit.name(),
            r.location,
            r.values.len(),
            r.fs_hz
        ));
    }
    l.push(format!("conditioning: {}", conditioning_text(c)));
    l.push(format!("alignment: {}", alignment_text(set, c)));
    l.push(format!(
        "window: {:.3}–{:.3} s of simulated time ({} samples, where every aligned record overlaps the course)",
        c.window.start_s,
        c.window.end_s,
        c.time_s.len()
    ));
    l
}

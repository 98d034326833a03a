//! `trackride frf`: frequency response of the linear model from the road to a channel.

use anyhow::Result;
use clap::{Args, ValueEnum};
use serde::Serialize;
use trackride::transmissibility::{self, FrfInput, FrfPoint, LinearOutput};
use trackride::{Model, Vehicle, units};

use super::print_json;
use crate::table::{Align, Table};

/// Left/right relation of the road input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Tracks {
    /// Both tracks in phase (bounce and pitch).
    InPhase,
    /// Tracks in anti-phase (roll).
    AntiPhase,
}

impl Tracks {
    /// The value as the user types it: `in-phase` or `anti-phase`.
    fn as_str(self) -> &'static str {
        match self {
            Tracks::InPhase => "in-phase",
            Tracks::AntiPhase => "anti-phase",
        }
    }
}

#[derive(Args, Debug)]
pub struct FrfArgs {
    /// Output channel (e.g. accel_hull_cg, accel_seat, accel_hull_L1, pitch_rate, susp_force_L4).
    #[arg(long, value_name = "CHANNEL")]
    pub to: String,
    /// Divide by this channel's response (e.g. --to accel_seat --from accel_hull_cg).
    #[arg(long, value_name = "CHANNEL")]
    pub from: Option<String>,
    /// `road` (a sinusoidal road under all stations with their delays) or one station (L1, R3, …).
    #[arg(long, default_value = "road", value_name = "STATION|road")]
    pub input: String,
    /// Speed for the road input, km/h.
    #[arg(long, default_value_t = 15.0, value_name = "V", value_parser = crate::args::speed_kmh, allow_hyphen_values = true)]
    pub speed_kmh: f64,
    /// Left/right phase of the road input.
    #[arg(long, value_enum, default_value_t = Tracks::InPhase)]
    pub tracks: Tracks,
    /// Lowest frequency, Hz.
    #[arg(long = "fmin-hz", alias = "fmin", default_value_t = 0.1, value_name = "HZ", value_parser = crate::args::frequency_hz, allow_hyphen_values = true)]
    pub fmin: f64,
    /// Highest frequency, Hz.
    #[arg(long = "fmax-hz", alias = "fmax", default_value_t = 30.0, value_name = "HZ", value_parser = crate::args::frequency_hz, allow_hyphen_values = true)]
    pub fmax: f64,
    /// Number of log-spaced points.
    #[arg(long, default_value_t = 300, value_parser = crate::args::sweep_points, allow_hyphen_values = true)]
    pub points: usize,
    /// Road wavelength whose excitation frequency v/λ is marked, m.
    #[arg(long, default_value_t = 7.0, value_name = "M", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub wavelength_m: f64,
    /// Print every point in the table (by default about 25 of them, with
    /// the excitation frequency and the peak; `--json` always has all).
    #[arg(long)]
    pub all: bool,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    // Magnitude and phase against frequency (Bode), the excitation
    // frequency marked.
    #[command(flatten)]
    pub plot: super::plot::PlotArg,
}

pub fn run(v: &Vehicle, a: &FrfArgs) -> Result<()> {
    let model = Model::from_vehicle(v);
    let out = LinearOutput::by_name(v, &model, &a.to)?;
    let reference = match &a.from {
        Some(f) => Some(LinearOutput::by_name(v, &model, f)?),
        None => None,
    };
    let speed_mps = units::kmh_to_mps(a.speed_kmh);
    if !(speed_mps.is_finite() && speed_mps > 0.0) {
        usage_bail!("--speed-kmh must be positive, got {}", a.speed_kmh);
    }
    let input = frf_input(v, a, speed_mps)?;
    if a.fmin >= a.fmax {
        usage_bail!("--fmin-hz {} must be below --fmax-hz {}", a.fmin, a.fmax);
    }
    a.plot.check()?;
    let mut freqs = transmissibility::log_frequencies(a.fmin, a.fmax, a.points)?;
    let f_exc = speed_mps / a.wavelength_m;
    if f_exc > a.fmin && f_exc < a.fmax && a.input == "road" {
        freqs.push(f_exc);
        freqs.sort_by(f64::total_cmp);
    }
    let mut pts =
        transmissibility::frequency_response(v, &model, &out, reference.as_ref(), input, &freqs)?;
    // Shown in the display units (an angular rate in deg/s): H times the
    // output's display scale, over the reference's for a ratio.
    let scale =
        out.kind.display_scale() / reference.as_ref().map_or(1.0, |r| r.kind.display_scale());
    for p in &mut pts {
        p.h *= scale;
    }
    // A ratio to a reference that does not respond to this input (a road
    // channel of another station, a channel the input cannot move) is 0/0.
    if let (Some(f), Some(p)) = (&a.from, pts.iter().find(|p| !p.magnitude().is_finite())) {
        usage_bail!(
            "--from {f}: does not respond to --input {} (zero response at {:.3} Hz), so --to {} / --from {f} is undefined; choose a reference that the input moves",
            a.input,
            p.frequency_hz,
            a.to
        );
    }
    let response = Computed {
        unit: match &reference {
            Some(_) => "ratio".to_string(),
            None => format!("{}/m", out.kind.display_unit()),
        },
        is_acc: reference.is_none() && out.kind == trackride::sim::ChannelKind::Acceleration,
        f_exc,
        pts,
    };
    let plotted = match &a.plot.plot {
        Some(_) => a.plot.write(&bode_svg(v, a, &response)?)?,
        None => None,
    };
    if a.json {
        return print_frf_json(v, a, &response);
    }
    print_frf_table(v, a, &response);
    if let Some(p) = plotted {
        outln!("\nwrote {}", p.display());
    }
    Ok(())
}

/// `--plot`: |H| (log–log) over the phase (log–linear), the road's
/// excitation frequency marked when it is in the band of a road input.
fn bode_svg(v: &Vehicle, a: &FrfArgs, r: &Computed) -> Result<String> {
    use crate::render::plots::{Scale, Series, VLine, XyPlot, palette};
    let what = match &a.from {
        Some(f) => format!("{} / {f}", a.to),
        None => a.to.clone(),
    };
    let mark = (a.input == "road" && r.f_exc > a.fmin && r.f_exc < a.fmax).then(|| VLine {
        label: format!("excitation v/λ = {:.3} Hz", r.f_exc),
        color: palette::MARK,
        x: r.f_exc,
    });
    let mut mag = XyPlot::new(
        "plot-frf-magnitude",
        &format!(
            "{}: {what} from {} at {} km/h",
            v.name, a.input, a.speed_kmh
        ),
        "frequency [Hz]",
        &format!("|H| [{}]", r.unit),
    );
    mag.x_scale = Scale::Log;
    mag.y_scale = Scale::Log;
    mag.size = (760, 340);
    let color = super::plot::COLORS[0];
    mag.series.push(Series::new(
        "magnitude",
        color,
        r.pts
            .iter()
            .map(|p| (p.frequency_hz, p.magnitude()))
            .collect(),
    ));
    let mut phase = XyPlot::new("plot-frf-phase", "", "frequency [Hz]", "phase [deg]");
    phase.x_scale = Scale::Log;
    phase.size = (760, 260);
    phase.phase_y_axis();
    phase.series.push(Series::new(
        "phase",
        color,
        r.pts
            .iter()
            .map(|p| (p.frequency_hz, p.phase_deg()))
            .collect(),
    ));
    if let Some(m) = mark {
        mag.vlines.push(m.clone());
        phase.vlines.push(m);
    }
    super::plot::stack(&[mag.render()?, phase.render()?])
}

/// A computed frequency response with what its printing needs.
struct Computed {
    /// Unit of |H|: output unit per m of road, or "ratio".
    unit: String,
    /// Whether the output is an acceleration per road displacement (so
    /// |H|/ω² is the acceleration transmissibility).
    is_acc: bool,
    /// The road's excitation frequency v/λ, Hz.
    f_exc: f64,
    /// The points, ascending in frequency.
    pts: Vec<FrfPoint>,
}

/// `--input`: the road under every station (with `--tracks`), or one station.
fn frf_input(v: &Vehicle, a: &FrfArgs, speed_mps: f64) -> Result<FrfInput> {
    let input = if a.input == "road" {
        FrfInput::Road {
            speed_mps,
            right_phase_rad: if a.tracks == Tracks::AntiPhase {
                std::f64::consts::PI
            } else {
                0.0
            },
        }
    } else {
        match v.stations.iter().position(|s| s.name == a.input) {
            Some(i) => FrfInput::Station(i),
            None => {
                let names: Vec<&str> = v.stations.iter().map(|s| s.name.as_str()).collect();
                usage_bail!(
                    "--input {}: no such station; use road or one of {}",
                    a.input,
                    names.join(", ")
                );
            }
        }
    };
    Ok(input)
}

/// `trackride frf --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct FrfJson<'a> {
    vehicle: &'a str,
    to: &'a str,
    from: Option<&'a str>,
    input: &'a str,
    /// [`Tracks::as_str`].
    tracks: &'static str,
    speed_kmh: f64,
    /// Unit of `magnitude`.
    unit: &'a str,
    excitation_frequency_hz: f64,
    points: Vec<FrfPointJson>,
}

/// One frequency of `--json`.
#[derive(Serialize)]
struct FrfPointJson {
    frequency_hz: f64,
    magnitude: f64,
    phase_deg: f64,
    /// `|H| / ω²` for an acceleration per road displacement.
    acceleration_transmissibility: Option<f64>,
}

/// `--json`: every point.
fn print_frf_json(v: &Vehicle, a: &FrfArgs, r: &Computed) -> Result<()> {
    let points = r
        .pts
        .iter()
        .map(|p| {
            let w = std::f64::consts::TAU * p.frequency_hz;
            FrfPointJson {
                frequency_hz: p.frequency_hz,
                magnitude: p.magnitude(),
                phase_deg: p.phase_deg(),
                acceleration_transmissibility: r.is_acc.then(|| p.magnitude() / (w * w)),
            }
        })
        .collect();
    print_json(&FrfJson {
        vehicle: &v.name,
        to: &a.to,
        from: a.from.as_deref(),
        input: &a.input,
        tracks: a.tracks.as_str(),
        speed_kmh: a.speed_kmh,
        unit: &r.unit,
        excitation_frequency_hz: r.f_exc,
        points,
    })
}

/// The table: about 25 rows, the excitation frequency marked, then the peak.
fn print_frf_table(v: &Vehicle, a: &FrfArgs, r: &Computed) {
    let Computed {
        unit,
        is_acc,
        f_exc,
        pts,
    } = r;
    let (is_acc, f_exc) = (*is_acc, *f_exc);
    let peak = pts.iter().fold(
        pts[0],
        |b, p| if p.magnitude() > b.magnitude() { *p } else { b },
    );
    let at_exc = pts.iter().find(|p| (p.frequency_hz - f_exc).abs() < 1e-12);
    let what = match &a.from {
        Some(f) => format!("{} / {}", a.to, f),
        None => a.to.clone(),
    };
    let input_desc = if a.input == "road" {
        format!(
            "sinusoidal road at {} km/h, tracks {}, every station with its delay x_i/v",
            a.speed_kmh,
            a.tracks.as_str()
        )
    } else {
        format!("unit road displacement under station {} only", a.input)
    };
    outln!(
        "Frequency response of {what} [{unit}] of {}\ninput: {input_desc}\n",
        v.name
    );
    let mut t = Table::new(
        &[
            "f Hz",
            "|H|",
            "phase deg",
            if is_acc {
                "|H|/ω² (accel. ratio)"
            } else {
                ""
            },
        ],
        &[Align::Right, Align::Right, Align::Right, Align::Right],
    );
    let step = if a.all { 1 } else { (pts.len() / 25).max(1) };
    let mut shown = 0;
    for (k, p) in pts.iter().enumerate() {
        let mark = at_exc.is_some_and(|e| e.frequency_hz == p.frequency_hz);
        let is_peak = p.frequency_hz == peak.frequency_hz;
        if k % step != 0 && !mark && !is_peak {
            continue;
        }
        shown += 1;
        let w = std::f64::consts::TAU * p.frequency_hz;
        // The marks keep the digits aligned: every row ends in two characters.
        let tag = match (mark, is_peak) {
            (true, _) => " ←",
            (false, true) => " ^",
            (false, false) => "  ",
        };
        t.row(vec![
            format!("{:.3}{tag}", p.frequency_hz),
            format!("{:.5}", p.magnitude()),
            format!("{:.1}", p.phase_deg()),
            if is_acc {
                format!("{:.4}", p.magnitude() / (w * w))
            } else {
                String::new()
            },
        ]);
    }
    out!("{}", t.render());
    if shown < pts.len() {
        outln!(
            "\n{shown} of {} points shown (every {step}th, the excitation frequency and the peak); --all prints every point, --json gives all",
            pts.len()
        );
    }
    outln!(
        "\npeak |H| = {:.5} at {:.3} Hz (marked ^)",
        peak.magnitude(),
        peak.frequency_hz
    );
    if let Some(e) = at_exc {
        outln!(
            "at the excitation frequency v/λ = {:.4} Hz (λ = {} m, marked ←): |H| = {:.5}, phase {:.1}°",
            f_exc,
            a.wavelength_m,
            e.magnitude(),
            e.phase_deg()
        );
    }
}

//! `trackride export road-input`: the input `u = [r; ṙ]` of the exported
//! state space over a course, sampled at `t_k = k dt` exactly as
//! `trackride simulate` reads the road ([`trackride::sim::RoadCursor`]):
//! to drive the state space (MATLAB `lsim`, `scipy.signal.lsim`) or an FMU
//! over the same road as a `simulate` run.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use trackride::sim::{self, RoadInput};
use trackride::{Vehicle, units};

use super::{Format, check_target, choose_format, written_by};
use crate::commands::fnv1a_hex;
use crate::formats::{Value, Variable, mat5, npz};
use crate::simulation::{RoadArgs, load_course};

#[derive(Args, Debug)]
pub struct RoadInputArgs {
    #[command(flatten)]
    pub road: RoadArgs,
    /// Output file: .csv, .mat or .npz; the format follows the extension
    /// unless --format is given.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// File format (csv, mat or npz).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Replace FILE even when it is not a trackride export.
    #[arg(long)]
    pub force: bool,
}

/// The formats this export writes.
const FORMATS: [Format; 3] = [Format::Csv, Format::Mat, Format::Npz];

/// How the CSV export's header starts (what marks a file as trackride's).
pub const CSV_HEADER_START: &str = "time [s],road_";

/// Most values (samples × (1 + 2 stations)) one export holds: 400 MB.
pub const MAX_VALUES: f64 = 5e7;

/// `trackride export road-input`.
///
/// # Errors
/// [`crate::usage::UsageError`] naming the option for a bad `--out`,
/// `--format`, `--course`, or a `--duration-s` and `--dt-s` giving too many
/// samples; an I/O error when the file cannot be written.
pub fn run(vehicle: &Vehicle, text: &str, args: &RoadInputArgs) -> Result<()> {
    let format = choose_format(&args.out, args.format, &FORMATS)?;
    if args.road.dt > args.road.duration {
        usage_bail!(
            "--dt-s {} s is longer than --duration-s {} s",
            args.road.dt,
            args.road.duration
        );
    }
    let samples = (args.road.duration / args.road.dt).round() + 1.0;
    let m = vehicle.stations.len();
    if samples > sim::MAX_SAMPLES as f64 || samples * (1 + 2 * m) as f64 > MAX_VALUES {
        usage_bail!(
            "--duration-s {} at --dt-s {}: {samples} samples of {} values, above the limit of {MAX_VALUES:e} values; shorten --duration-s or coarsen --dt-s",
            args.road.duration,
            args.road.dt,
            1 + 2 * m
        );
    }
    check_target(&args.out, format, args.force)?;
    let loaded = load_course(&args.road.course)?;
    let speed_mps = units::kmh_to_mps(args.road.speed_kmh);
    let road = RoadInput::new(vehicle, &loaded.course, speed_mps);
    let n = samples as usize;
    let (t, u) = sample(&road, args.road.dt, n);
    let names: Vec<String> = input_names(vehicle);
    let bytes = match format {
        Format::Csv => csv(&names, &t, &u),
        Format::Mat | Format::Npz => {
            let mut units_list = vec!["m"; m];
            units_list.extend(vec!["m/s"; m]);
            let vars = vec![
                Variable::new("t", Value::column(&t)),
                Variable::new(
                    "u",
                    Value::Matrix {
                        rows: n,
                        cols: 2 * m,
                        data: u,
                    },
                ),
                Variable::new("input_names", Value::texts(&names)),
                Variable::new("input_units", Value::texts(units_list)),
                Variable::new("course_name", Value::Text(loaded.course.name.clone())),
                Variable::new(
                    "course_fnv1a64",
                    Value::Text(fnv1a_hex(loaded.text.as_bytes())),
                ),
                Variable::new("speed_mps", Value::scalar(speed_mps)),
                Variable::new("vehicle_name", Value::Text(vehicle.name.clone())),
                Variable::new("vehicle_fnv1a64", Value::Text(fnv1a_hex(text.as_bytes()))),
                Variable::new("tool", Value::Text(written_by())),
            ];
            if format == Format::Mat {
                mat5::write(&format!("Created by: {}", written_by()), &vars)
            } else {
                npz::write(&written_by(), &vars)?
            }
        }
        Format::Json | Format::Fmu => {
            unreachable!("choose_format refuses json and fmu for a road input")
        }
    };
    let path = super::write(&args.out, &bytes)?;
    outln!(
        "wrote {}: the road under the {m} stations of {} over {} at {} km/h, {n} samples at dt = {} s",
        path.display(),
        vehicle.name,
        loaded.course.name,
        args.road.speed_kmh,
        args.road.dt
    );
    Ok(())
}

/// `road_<station>` then `road_vel_<station>`, as the state space names its inputs.
fn input_names(vehicle: &Vehicle) -> Vec<String> {
    let mut names: Vec<String> = vehicle
        .stations
        .iter()
        .map(|s| format!("road_{}", s.name))
        .collect();
    names.extend(
        vehicle
            .stations
            .iter()
            .map(|s| format!("road_vel_{}", s.name)),
    );
    names
}

/// The times `k dt` and the inputs, row-major (`n × 2m`: heights, then rates).
fn sample(road: &RoadInput<'_>, dt: f64, n: usize) -> (Vec<f64>, Vec<f64>) {
    let m = road.n_stations();
    let mut cursor = road.cursor();
    let (mut r, mut rd) = (vec![0.0; m], vec![0.0; m]);
    let mut t = Vec::with_capacity(n);
    let mut u = Vec::with_capacity(n * 2 * m);
    for k in 0..n {
        // As the time march: t_k = k as f64 · dt.
        let tk = k as f64 * dt;
        cursor.eval(tk, &mut r, &mut rd);
        t.push(tk);
        u.extend_from_slice(&r);
        u.extend_from_slice(&rd);
    }
    (t, u)
}

/// `time [s],road_L1 [m],…,road_vel_L1 [m/s],…` then a row per sample
/// (shortest round-trip floats).
fn csv(names: &[String], t: &[f64], u: &[f64]) -> Vec<u8> {
    let m2 = names.len();
    let mut out = b"time [s]".to_vec();
    for (i, name) in names.iter().enumerate() {
        let unit = if i < m2 / 2 { "m" } else { "m/s" };
        out.extend_from_slice(format!(",{name} [{unit}]").as_bytes());
    }
    out.push(b'\n');
    let mut buf = ryu::Buffer::new();
    for (k, tk) in t.iter().enumerate() {
        out.extend_from_slice(buf.format(*tk).as_bytes());
        for v in &u[k * m2..(k + 1) * m2] {
            out.push(b',');
            if *v == 0.0 {
                out.push(b'0');
            } else {
                out.extend_from_slice(buf.format(*v).as_bytes());
            }
        }
        out.push(b'\n');
    }
    out
}

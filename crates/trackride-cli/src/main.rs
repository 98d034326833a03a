//! `trackride`: command-line front end of the trackride engine.

/// `println!` that ends the process quietly when stdout is a closed pipe
/// (`trackride modal | head`), instead of panicking.
macro_rules! outln {
    () => {
        $crate::write_stdout("\n")
    };
    ($($t:tt)*) => {
        $crate::write_stdout(&format!("{}\n", format_args!($($t)*)))
    };
}

/// `print!` with the same closed-pipe handling as `outln!`.
macro_rules! out {
    ($($t:tt)*) => {
        $crate::write_stdout(&format!($($t)*))
    };
}

/// Return a [`usage::UsageError`] (exit code 2) from the enclosing
/// function: `usage_bail!("--points {n}: must be at least 2")`.
macro_rules! usage_bail {
    ($($t:tt)*) => {
        return Err($crate::usage::UsageError(format!($($t)*)).into())
    };
}

mod args;
mod columnar;
mod commands;
mod exit;
mod formats;
mod output;
mod render;
mod report;
mod simulation;
mod table;
mod usage;

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};
use trackride::Vehicle;
use trackride::vehicle::{BMP2_FILE_NAME, BMP2_TOML};

/// Ride dynamics of tracked vehicles with torsion-bar suspension.
#[derive(Parser)]
#[command(name = "trackride", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `--vehicle`, on the commands that model a vehicle (not on `vehicle`,
/// `course`, `compare`, `calibrate` and `study`, whose files name theirs).
#[derive(clap::Args, Clone, Debug)]
struct VehicleArg {
    /// Vehicle file (TOML). Default: the embedded ICV BMP-II of the paper.
    // Global so that `export --vehicle FILE fmu` and `export fmu --vehicle
    // FILE` both work; on the other commands it has no subcommand to reach.
    #[arg(long, global = true, value_name = "FILE")]
    vehicle: Option<PathBuf>,
}

/// A hidden `--vehicle` on the commands whose files name their vehicle, so
/// that a user who gives one is told where the vehicle comes from instead
/// of getting a bare "unexpected argument".
#[derive(clap::Args, Clone, Debug)]
struct RefusedVehicleArg {
    #[arg(long, hide = true, value_name = "FILE")]
    vehicle: Option<PathBuf>,
}

impl RefusedVehicleArg {
    /// `Err` naming the option and where `command`'s vehicle comes from.
    fn refuse(&self, command: &str, source: &str) -> Result<()> {
        match &self.vehicle {
            Some(v) => Err(commands::UsageError(format!(
                "--vehicle {}: {command} takes no --vehicle; its vehicle is {source}",
                v.display()
            ))
            .into()),
            None => Ok(()),
        }
    }
}

#[derive(Subcommand)]
enum Command {
    /// Show or validate vehicle files.
    Vehicle {
        #[command(subcommand)]
        action: VehicleAction,
    },
    /// Show or validate course files.
    Course {
        #[command(subcommand)]
        action: CourseAction,
    },
    /// Suspension rates from geometry (paper Eqs. 1–3) beside the values used.
    Params {
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        vehicle: VehicleArg,
    },
    /// The assembled M, C, K and road-input matrices K_r, C_r.
    Matrices {
        /// Print JSON: {"dofs", "stations", "M", "C", "K", "K_r", "C_r"}.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        vehicle: VehicleArg,
    },
    /// Static equilibrium under gravity: wheel loads beside the paper's Table 6.
    Static {
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        vehicle: VehicleArg,
    },
    /// Drive the vehicle over a course; write channels.csv and summary.json.
    Simulate {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: commands::simulate::SimulateArgs,
    },
    /// The output channels a simulation records (names for --channels, --cross, --to).
    Channels {
        /// Print JSON: [{"name", "unit", "description"}].
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        vehicle: VehicleArg,
    },
    /// Frequency response |H(f)| and phase from the road to a channel.
    Frf {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: commands::frf::FrfArgs,
    },
    /// Road loads into the hull: simulated forces, Eq. 10, strain calibration.
    Loads {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: commands::loads::LoadsArgs,
    },
    /// Ride comfort (ISO 2631-1: a_w, MTVV, VDV, crest factor, comfort class)
    /// and absorbed power at the seat and the floor under it, or of a measured record.
    Comfort {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: commands::comfort::ComfortArgs,
    },
    /// Ride-limiting speed: for each roughness level (ISO 8608 class or RMS
    /// height) the speed at which absorbed power at the seat reaches a limit;
    /// optionally a half-round obstacle's peak seat acceleration limit.
    RideLimit {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: commands::ride_limit::RideLimitArgs,
    },
    /// A measurement set (manifest.toml + CSV) against the simulation of the
    /// same test: peak-to-peak, RMS, correlation, transmissibility, road loads.
    Compare {
        #[command(flatten)]
        vehicle: RefusedVehicleArg,
        #[command(flatten)]
        args: commands::compare::CompareArgs,
    },
    /// Fit vehicle parameters to modal and measured targets (bounded least
    /// squares); write calibrated.toml and calibration.json.
    Calibrate {
        #[command(flatten)]
        vehicle: RefusedVehicleArg,
        #[command(flatten)]
        args: commands::calibrate::CalibrateArgs,
    },
    /// Export the model to other tools: the linear state space (MATLAB
    /// .mat, NumPy .npz, JSON), the road input it takes over a course, and
    /// the vehicle as an FMI 3.0 co-simulation FMU.
    Export {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: commands::export::ExportArgs,
    },
    /// The paper's whole study: report.html with plots, tables/*.csv, summary.json.
    Report {
        #[command(flatten)]
        vehicle: VehicleArg,
        #[command(flatten)]
        args: report::ReportArgs,
    },
    /// A design study: many variants of the vehicle (grid, Latin hypercube,
    /// Sobol' or a search) on objectives and constraints; variants.csv,
    /// pareto.csv, sensitivity.csv, summary.json, study.html, best.toml.
    Study {
        #[command(flatten)]
        vehicle: RefusedVehicleArg,
        #[command(flatten)]
        args: commands::study::StudyArgs,
    },
    /// Undamped and damped modes beside the paper's Table 4.
    Modal {
        /// Print JSON instead of tables.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        vehicle: VehicleArg,
        // Damping ratio against natural frequency of every damped mode.
        #[command(flatten)]
        plot: commands::plot::PlotArg,
    },
}

#[derive(Subcommand)]
enum CourseAction {
    /// List the embedded courses.
    List,
    /// Print an embedded course file (a valid file to copy and edit).
    Show {
        /// Embedded course name (sine-7m, apg-bumps, iso-d).
        name: String,
    },
    /// Validate a course file and summarise it.
    Check {
        /// The file to check.
        file: PathBuf,
    },
}

#[derive(Subcommand)]
enum VehicleAction {
    /// Print the embedded default vehicle file (a valid file to copy and edit).
    Show,
    /// Validate a vehicle file and summarise it.
    Check {
        /// The file to check.
        file: PathBuf,
    },
}

/// Write to stdout; exit 0 quietly if the reader has gone away, 1 on any
/// other write error.
pub fn write_stdout(s: &str) {
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    if let Err(e) = o.write_all(s.as_bytes()).and_then(|()| o.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

/// The command line with a leading `--vehicle FILE` (or `--vehicle=FILE`)
/// moved behind the subcommand's name: `trackride --vehicle v.toml modal`,
/// the form of the versions where the option was global, reads as
/// `trackride modal --vehicle v.toml`, so a command that does not take the
/// option still refuses it.
fn vehicle_after_command(mut args: Vec<OsString>) -> Vec<OsString> {
    let taken = match args.get(1).and_then(|a| a.to_str()) {
        Some("--vehicle") if args.len() > 2 => 2,
        Some(a) if a.starts_with("--vehicle=") => 1,
        _ => return args,
    };
    if args.len() <= 1 + taken {
        return args;
    }
    let moved: Vec<OsString> = args.drain(1..1 + taken).collect();
    // After the subcommand's name (now at 1).
    let at = 2;
    args.splice(at..at, moved);
    args
}

fn main() -> ExitCode {
    let cli = Cli::parse_from(vehicle_after_command(std::env::args_os().collect()));
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", message(&e));
            ExitCode::from(exit::code(&e))
        }
    }
}

/// The error and its causes joined by `: `, each cause left out when the
/// message before it already says it (an error that prints its source, as
/// `class A: at 0.278 m/s: …` does, is not repeated by the chain).
fn message(e: &anyhow::Error) -> String {
    let mut out = String::new();
    let mut previous = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !previous.is_empty() && previous.contains(&text) {
            continue;
        }
        if !out.is_empty() {
            out.push_str(": ");
        }
        out.push_str(&text);
        previous = text;
    }
    out
}

/// The vehicle selected by `--vehicle`, or the embedded default.
fn load_vehicle(path: Option<&PathBuf>) -> Result<Vehicle, trackride::VehicleError> {
    load_vehicle_text(path).map(|(v, _, _)| v)
}

/// The vehicle with its source text and a label naming where it came from.
fn load_vehicle_text(
    path: Option<&PathBuf>,
) -> Result<(Vehicle, String, String), trackride::VehicleError> {
    let (text, label) = match path {
        Some(p) => (
            trackride::input::read_text(p, trackride::input::FileKind::Toml)?,
            p.display().to_string(),
        ),
        None => (BMP2_TOML.to_string(), BMP2_FILE_NAME.to_string()),
    };
    // The physical checks (mechanism, wheel lift, attitude, sag) refuse the
    // file for every command; their warnings go to stderr.
    let checked = Vehicle::from_toml_str_checked(&text, &label)?;
    for w in &checked.warnings {
        eprintln!("warning: {w}");
    }
    Ok((checked.vehicle, text, label))
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Vehicle {
            action: VehicleAction::Show,
        } => {
            out!("{BMP2_TOML}");
            Ok(())
        }
        Command::Vehicle {
            action: VehicleAction::Check { file },
        } => {
            let v = Vehicle::from_file_checked(&file)?;
            out!(
                "{}",
                commands::vehicle::check_summary(&file.display().to_string(), &v)
            );
            Ok(())
        }
        Command::Course { action } => commands::course::run(action),
        Command::Params { json, vehicle } => {
            commands::params::run(&load_vehicle(vehicle.vehicle.as_ref())?, json)
        }
        Command::Matrices { json, vehicle } => {
            commands::matrices::run(&load_vehicle(vehicle.vehicle.as_ref())?, json)
        }
        Command::Static { json, vehicle } => {
            commands::statics::run(&load_vehicle(vehicle.vehicle.as_ref())?, json)
        }
        Command::Channels { json, vehicle } => {
            commands::simulate::list_channels(&load_vehicle(vehicle.vehicle.as_ref())?, json)
        }
        Command::Simulate { vehicle, args } => {
            let (v, text, label) = load_vehicle_text(vehicle.vehicle.as_ref())?;
            commands::simulate::run(&v, &text, &label, &args)
        }
        Command::Frf { vehicle, args } => {
            commands::frf::run(&load_vehicle(vehicle.vehicle.as_ref())?, &args)
        }
        Command::Loads { vehicle, args } => {
            commands::loads::run(&load_vehicle(vehicle.vehicle.as_ref())?, &args)
        }
        Command::Comfort { vehicle, args } => {
            commands::comfort::run(&load_vehicle(vehicle.vehicle.as_ref())?, &args)
        }
        Command::RideLimit { vehicle, args } => {
            commands::ride_limit::run(&load_vehicle(vehicle.vehicle.as_ref())?, &args)
        }
        Command::Compare { vehicle, args } => {
            vehicle.refuse("compare", "the manifest's conditions.vehicle")?;
            commands::compare::run(&args)
        }
        Command::Calibrate { vehicle, args } => {
            vehicle.refuse("calibrate", "the calibration file's `vehicle`")?;
            commands::calibrate::run(&args)
        }
        Command::Export { vehicle, args } => {
            let (v, text, label) = load_vehicle_text(vehicle.vehicle.as_ref())?;
            commands::export::run(&v, &text, &label, &args)
        }
        Command::Modal {
            json,
            vehicle,
            plot,
        } => commands::modal::run(&load_vehicle(vehicle.vehicle.as_ref())?, json, &plot),
        Command::Study { vehicle, args } => {
            vehicle.refuse(
                "study",
                "named in the study file (`vehicle = \"bmp2\"` or a file relative to it)",
            )?;
            commands::study::run(&args)
        }
        Command::Report { vehicle, args } => {
            let (v, text, label) = load_vehicle_text(vehicle.vehicle.as_ref())?;
            report::run(&v, &text, &label, &args)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{message, vehicle_after_command};

    #[test]
    fn a_leading_vehicle_option_goes_behind_the_command() {
        let v = |a: &[&str]| -> Vec<String> {
            vehicle_after_command(a.iter().map(Into::into).collect())
                .into_iter()
                .map(|s| s.into_string().unwrap())
                .collect()
        };
        assert_eq!(
            v(&["tr", "--vehicle", "v.toml", "modal", "--json"]),
            ["tr", "modal", "--vehicle", "v.toml", "--json"]
        );
        assert_eq!(
            v(&["tr", "--vehicle=v.toml", "export", "fmu"]),
            ["tr", "export", "--vehicle=v.toml", "fmu"]
        );
        // Nothing to move behind, or nothing to move.
        assert_eq!(
            v(&["tr", "--vehicle", "v.toml"]),
            ["tr", "--vehicle", "v.toml"]
        );
        assert_eq!(
            v(&["tr", "modal", "--vehicle", "v"]),
            ["tr", "modal", "--vehicle", "v"]
        );
    }

    /// An error whose message includes its source's.
    #[derive(Debug)]
    struct Outer(Inner);

    #[derive(Debug)]
    struct Inner;

    impl std::fmt::Display for Outer {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "outer: {}", self.0)
        }
    }

    impl std::fmt::Display for Inner {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            f.write_str("inner")
        }
    }

    impl std::error::Error for Outer {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    impl std::error::Error for Inner {}

    #[test]
    fn a_cause_the_message_already_says_is_not_repeated() {
        assert_eq!(message(&anyhow::Error::new(Outer(Inner))), "outer: inner");
        let e = anyhow::Error::new(Inner).context("while reading");
        assert_eq!(message(&e), "while reading: inner");
    }
}

//! `trackride export fmu`: the vehicle as an FMI 3.0 co-simulation FMU
//! (a zip: `modelDescription.xml`, `binaries/<platform>/trackride_fmu.so`,
//! `resources/vehicle.toml` and `resources/trackride-fmu.toml`). The model
//! description, the resources and the token come from
//! [`trackride_fmu::ExportedModel`], the same code the binary runs at
//! instantiation; the binary is the `trackride-fmu` crate's shared
//! library, found next to the `trackride` executable or given with
//! `--binary`.

use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use trackride::Vehicle;
use trackride::sim::stepper::default_channels;
use trackride_fmu::{ExportedModel, FmuConfig, FmuError, SolverName};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use super::{Format, check_target, written_by};
use crate::simulation::{SolverArg, ToleranceArgs};
use crate::usage::UsageError;

#[derive(Args, Debug)]
pub struct FmuArgs {
    /// Output file (.fmu).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Solver of each communication step: the exact discretisation of the
    /// linear model, or the adaptive nonlinear solver (asymmetric dampers,
    /// lift-off, bump stops) inside the step.
    #[arg(long, value_enum, default_value_t = SolverArg::Linear)]
    pub solver: SolverArg,
    /// Outputs, comma-separated channel names (`trackride channels` lists
    /// them), or `all` (every channel but road_*, which are inputs);
    /// default: accel_hull_cg, accel_seat, pitch_rate, roll_rate and every
    /// susp_force_* and susp_defl_*.
    #[arg(long, value_delimiter = ',', value_name = "NAME,...")]
    pub outputs: Vec<String>,
    /// The speed the road inputs are meant for, km/h (a documented parameter
    /// of the FMU; the road itself comes in through its inputs).
    #[arg(long, default_value_t = 15.0, value_name = "V", value_parser = crate::args::speed_kmh, allow_hyphen_values = true)]
    pub speed_kmh: f64,
    #[command(flatten)]
    pub tolerances: ToleranceArgs,
    /// The FMU's binary, the shared library of the trackride-fmu crate;
    /// default: libtrackride_fmu.so next to the trackride executable, or in
    /// deps/ beside it (cargo builds it with trackride).
    #[arg(long, value_name = "PATH")]
    pub binary: Option<PathBuf>,
    /// Replace FILE even when it is not a trackride export.
    #[arg(long)]
    pub force: bool,
}

/// A symbol every FMI 3.0 co-simulation binary exports (the check that
/// `--binary` is one).
const REQUIRED_SYMBOL: &[u8] = b"fmi3InstantiateCoSimulation";

/// `trackride export fmu`.
///
/// # Errors
/// [`UsageError`] naming the option for a bad `--out`, `--outputs`,
/// tolerance or `--binary` (or a binary that is not there); the engine's
/// error when the vehicle has no static equilibrium; an I/O error when the
/// file cannot be written.
pub fn run(vehicle: &Vehicle, text: &str, label: &str, args: &FmuArgs) -> Result<()> {
    if args
        .out
        .extension()
        .is_none_or(|e| !e.eq_ignore_ascii_case("fmu"))
    {
        usage_bail!("--out {}: an FMU's name ends in .fmu", args.out.display());
    }
    check_target(&args.out, Format::Fmu, args.force)?;
    let (binary_in_archive, binary) = binary(args.binary.as_deref())?;
    let config = FmuConfig {
        rtol: args.tolerances.rtol,
        atol: args.tolerances.atol,
        h_max_s: args.tolerances.h_max,
        ..FmuConfig::new(
            match args.solver {
                SolverArg::Linear => SolverName::Linear,
                // Inside a communication step the adaptive method runs.
                SolverArg::Nonlinear | SolverArg::Dopri5 => SolverName::Nonlinear,
            },
            args.speed_kmh,
            chosen_outputs(vehicle, &args.outputs)?,
        )
    };
    let model =
        ExportedModel::load(text, label, &config.to_toml()).map_err(|e| flagged(e, args))?;
    let mut files = model.archive_files();
    files.push((binary_in_archive.clone(), binary));
    let bytes = archive(&files, &binary_in_archive)?;
    let path = super::write(&args.out, &bytes)?;
    let m = vehicle.stations.len();
    outln!(
        "wrote {}: FMI 3.0 co-simulation FMU of {} ({} solver; inputs road_*, road_vel_*, force_* at {m} stations; {} outputs; {})",
        path.display(),
        vehicle.name,
        config.solver.as_str(),
        model.stepper.outputs().len(),
        binary_in_archive
    );
    Ok(())
}

/// The channel names of `--outputs`: the default set when none, every
/// channel for `all`, else those named (checked by the stepper), each once.
fn chosen_outputs(vehicle: &Vehicle, names: &[String]) -> Result<Vec<String>> {
    let names = crate::args::name_list("--outputs", names)?;
    Ok(match names.as_slice() {
        [] => default_channels(vehicle),
        // Every channel but the road heights, which are the inputs.
        ["all"] => trackride::sim::available_channels(vehicle)
            .into_iter()
            .map(|(name, _, _)| name)
            .filter(|name| {
                !vehicle
                    .stations
                    .iter()
                    .any(|s| *name == format!("road_{}", s.name))
            })
            .collect(),
        _ => names.into_iter().map(str::to_string).collect(),
    })
}

/// An export error with the option that caused it named.
fn flagged(e: FmuError, args: &FmuArgs) -> anyhow::Error {
    use trackride::sim::SimError;
    match &e {
        FmuError::Sim(SimError::BadSetting { name, reason, .. }) => {
            let flag = match *name {
                "channels" => format!(
                    "--outputs {}: {reason}; `trackride channels` lists them",
                    args.outputs.join(",")
                ),
                other => match args.tolerances.flag(other) {
                    Some(flag) => format!("{flag}: {reason}"),
                    None => return e.into(),
                },
            };
            UsageError(flag).into()
        }
        FmuError::NameClash { name } => UsageError(format!("--outputs {name}: {e}")).into(),
        _ => e.into(),
    }
}

/// The binary's path in the archive and its bytes: `--binary`, or the
/// library next to the running executable.
///
/// # Errors
/// [`UsageError`] when the platform has no FMI binaries folder, the file
/// is not there (saying how to build it) or is not an FMI 3.0 binary.
fn binary(given: Option<&Path>) -> Result<(String, Vec<u8>)> {
    let Some(in_archive) = trackride_fmu::binary_path_in_archive() else {
        usage_bail!(
            "export fmu: FMI 3.0 names no binaries folder for {}-{}",
            std::env::consts::ARCH,
            std::env::consts::OS
        );
    };
    let name = trackride_fmu::built_library_name();
    let (path, flag) = match given {
        Some(p) => (p.to_path_buf(), format!("--binary {}", p.display())),
        None => {
            // Beside the executable (`cargo build -p trackride-fmu`, or put
            // there by hand), or in deps/ beside it, where cargo leaves the
            // library it builds as trackride's dependency; when both are
            // there, the newer: a rebuild of trackride refreshes only the
            // one in deps/, and an older copy beside it would be stale.
            let exe = std::env::current_exe().context("cannot find the trackride executable")?;
            let dir = exe.parent().unwrap_or(Path::new("."));
            let beside = dir.join(&name);
            let in_deps = dir.join("deps").join(&name);
            let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
            let path = match (modified(&beside), modified(&in_deps)) {
                (Some(b), Some(d)) if d > b => in_deps,
                (None, Some(_)) => in_deps,
                _ => beside,
            };
            let flag = format!("the FMU binary {}", path.display());
            (path, flag)
        }
    };
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => usage_bail!(
            "{flag}: not found; build it with `cargo build --release -p trackride-fmu` (it lands next to target/release/trackride) or give its path with --binary"
        ),
        Err(e) => usage_bail!("{flag}: cannot read: {e}"),
    };
    if !bytes
        .windows(REQUIRED_SYMBOL.len())
        .any(|w| w == REQUIRED_SYMBOL)
    {
        usage_bail!(
            "{flag}: not an FMI 3.0 co-simulation binary (no fmi3InstantiateCoSimulation); give the {name} that `cargo build --release -p trackride-fmu` builds"
        );
    }
    Ok((in_archive, bytes))
}

/// The FMU archive of `files` (members stored, the binary executable),
/// its zip comment naming trackride (what marks it as trackride's own).
///
/// # Errors
/// When the zip writer fails.
fn archive(files: &[(String, Vec<u8>)], binary: &str) -> Result<Vec<u8>> {
    let mut zip = ZipWriter::new(Cursor::new(Vec::new()));
    let stored = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .large_file(false);
    for (name, bytes) in files {
        let mode = if name == binary { 0o755 } else { 0o644 };
        zip.start_file(name.as_str(), stored.unix_permissions(mode))
            .with_context(|| format!("{name}: cannot add to the FMU"))?;
        zip.write_all(bytes)
            .with_context(|| format!("{name}: cannot write into the FMU"))?;
    }
    zip.set_comment(written_by());
    Ok(zip.finish().context("cannot finish the FMU")?.into_inner())
}

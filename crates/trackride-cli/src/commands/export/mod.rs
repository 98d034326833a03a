//! `trackride export`: the model for other tools. `export state-space`
//! writes the linear state space (MATLAB `.mat`, NumPy `.npz`, JSON);
//! `export road-input` writes the road input it takes over a course, as
//! `trackride simulate` reads it; `export fmu` writes the vehicle as an
//! FMI 3.0 co-simulation FMU.
//!
//! Every export is one file, written atomically (a temporary name in the
//! same folder, then renamed). An existing file is replaced only when it is
//! recognisably trackride's own export of that format (the MAT-file header
//! or the zip comment naming trackride, the JSON `tool` field, the CSV's
//! road header), or with `--force`.

pub mod fmu;
pub mod road_input;
pub mod state_space;

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Subcommand};
use trackride::Vehicle;

use crate::formats::{mat5, npz};
use crate::usage::UsageError;

#[derive(Args, Debug)]
pub struct ExportArgs {
    #[command(subcommand)]
    pub what: ExportCommand,
}

#[derive(Subcommand, Debug)]
pub enum ExportCommand {
    /// The linear model as a state space ẋ = A x + B u, y = C x + D u + y0
    /// (and with --dt-s its exact first-order-hold discretisation), with
    /// named states, inputs (road height and rate under each station) and
    /// outputs: a MATLAB .mat, a NumPy .npz or JSON.
    StateSpace(state_space::StateSpaceArgs),
    /// The road input u = [road heights; road rates] under every station
    /// over a course, sampled as `trackride simulate` reads it (the input of
    /// the exported state space): CSV, .mat or .npz.
    RoadInput(road_input::RoadInputArgs),
    /// The vehicle as an FMI 3.0 co-simulation FMU: inputs the road height
    /// and rate under each station and a force added in each suspension
    /// unit (for an external controller), outputs the chosen channels;
    /// `fmi3DoStep` runs the linear or the nonlinear solver of `simulate`.
    Fmu(fmu::FmuArgs),
}

/// Run `trackride export …` for `vehicle` (its file's `text`, named `label`).
///
/// # Errors
/// As the subcommand.
pub fn run(vehicle: &Vehicle, text: &str, label: &str, args: &ExportArgs) -> Result<()> {
    match &args.what {
        ExportCommand::StateSpace(a) => state_space::run(vehicle, text, label, a),
        ExportCommand::RoadInput(a) => road_input::run(vehicle, text, a),
        ExportCommand::Fmu(a) => fmu::run(vehicle, text, label, a),
    }
}

/// A file format of `trackride export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// MATLAB level-5 MAT-file.
    Mat,
    /// NumPy .npz archive of .npy arrays.
    Npz,
    /// JSON.
    Json,
    /// CSV, a header row then one row per sample.
    Csv,
    /// FMI 3.0 FMU (a zip); not a `--format` choice.
    #[value(skip)]
    Fmu,
}

impl Format {
    /// The usual file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Mat => "mat",
            Format::Npz => "npz",
            Format::Json => "json",
            Format::Csv => "csv",
            Format::Fmu => "fmu",
        }
    }
}

/// The format asked for with `--format`, or else the one `--out`'s
/// extension names, among `allowed`.
///
/// # Errors
/// [`UsageError`] naming `--format` for a format this export does not
/// write, or `--out` for a name whose extension names none.
pub fn choose_format(out: &Path, format: Option<Format>, allowed: &[Format]) -> Result<Format> {
    let names = || {
        allowed
            .iter()
            .map(|f| f.extension())
            .collect::<Vec<_>>()
            .join(", ")
    };
    if let Some(f) = format {
        if !allowed.contains(&f) {
            usage_bail!(
                "--format {}: this export writes {} only",
                f.extension(),
                names()
            );
        }
        return Ok(f);
    }
    let ext = out
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match allowed
        .iter()
        .find(|f| ext.as_deref() == Some(f.extension()))
    {
        Some(f) => Ok(*f),
        None => Err(UsageError(format!(
            "--out {}: the extension names no format this export writes ({}); end the name in one of them or give --format",
            out.display(),
            names()
        ))
        .into()),
    }
}

/// Check `--out FILE` before any work: its folder exists, it is not a
/// folder or a link, and an existing file is trackride's own export in
/// `format` (or `force`).
///
/// # Errors
/// [`UsageError`] naming `--out`.
pub fn check_target(out: &Path, format: Format, force: bool) -> Result<()> {
    crate::output::check_parent_folder("--out", out)?;
    let Ok(meta) = std::fs::symlink_metadata(out) else {
        return Ok(());
    };
    if meta.file_type().is_symlink() {
        usage_bail!(
            "--out {}: is a symbolic link; trackride does not write through links",
            out.display()
        );
    }
    if meta.is_dir() {
        usage_bail!("--out {}: is a folder; give a file name", out.display());
    }
    if force {
        return Ok(());
    }
    let bytes = std::fs::read(out).unwrap_or_default();
    if !written_by_trackride(&bytes, format) {
        usage_bail!(
            "--out {}: exists and is not a trackride {} export; trackride does not replace a file it did not write: choose another name or pass --force",
            out.display(),
            format.extension()
        );
    }
    Ok(())
}

/// Who wrote a trackride export, as its header, comment or `tool` field says.
pub fn written_by() -> String {
    format!("trackride {}", env!("CARGO_PKG_VERSION"))
}

/// Whether `bytes` is a file trackride's export writes in `format`.
fn written_by_trackride(bytes: &[u8], format: Format) -> bool {
    match format {
        Format::Mat => {
            mat5::header_text(bytes).is_some_and(|t| t.contains("Created by: trackride"))
        }
        Format::Npz | Format::Fmu => {
            npz::comment(bytes).is_some_and(|c| c.starts_with("trackride"))
        }
        Format::Json => serde_json::from_slice::<serde_json::Value>(bytes)
            .ok()
            .and_then(|v| v.get("tool").and_then(|t| t.as_str()).map(str::to_string))
            .is_some_and(|t| t.starts_with("trackride")),
        Format::Csv => bytes.starts_with(road_input::CSV_HEADER_START.as_bytes()),
    }
}

/// Write the export atomically and say so.
///
/// # Errors
/// When the file cannot be written.
pub fn write(out: &Path, bytes: &[u8]) -> Result<PathBuf> {
    crate::output::write_atomic(out, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_from_the_extension_or_the_option() {
        let all = [Format::Mat, Format::Npz, Format::Json];
        assert_eq!(
            choose_format(Path::new("a/b.MAT"), None, &all).unwrap(),
            Format::Mat
        );
        assert_eq!(
            choose_format(Path::new("b.npz"), None, &all).unwrap(),
            Format::Npz
        );
        assert_eq!(
            choose_format(Path::new("b.dat"), Some(Format::Json), &all).unwrap(),
            Format::Json
        );
        let e = choose_format(Path::new("b.dat"), None, &all).unwrap_err();
        assert!(e.to_string().starts_with("--out b.dat"), "{e}");
        let e = choose_format(Path::new("b.csv"), Some(Format::Csv), &all).unwrap_err();
        assert!(e.to_string().starts_with("--format csv"), "{e}");
    }

    #[test]
    fn recognises_its_own_files_only() {
        let mat = mat5::write("Created by: trackride 0.1.0", &[]);
        assert!(written_by_trackride(&mat, Format::Mat));
        assert!(!written_by_trackride(
            &mat5::write("Created by: MATLAB", &[]),
            Format::Mat
        ));
        let z = npz::write("trackride 0.1.0", &[]).unwrap();
        assert!(written_by_trackride(&z, Format::Npz));
        assert!(!written_by_trackride(
            &npz::write("", &[]).unwrap(),
            Format::Npz
        ));
        assert!(written_by_trackride(
            br#"{"tool": "trackride 0.1.0"}"#,
            Format::Json
        ));
        assert!(!written_by_trackride(br#"{"tool": "other"}"#, Format::Json));
        assert!(!written_by_trackride(b"", Format::Json));
        assert!(!written_by_trackride(b"a,b\n", Format::Csv));
    }
}

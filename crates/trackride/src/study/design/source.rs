//! The vehicle a study or calibration file names: `bmp2` (the embedded
//! BMP-II) or a vehicle file, relative to the directory of the file that
//! names it.

use std::path::{Path, PathBuf};

use crate::input::{self, FileKind};
use crate::vehicle::{BMP2_FILE_NAME, BMP2_TOML, VehicleDocument, VehicleError};

/// The embedded vehicles a study file may name.
pub const EMBEDDED: [&str; 1] = ["bmp2"];

/// A vehicle as a study loaded it.
#[derive(Clone, Debug)]
pub struct VehicleSource {
    /// The document, validated.
    pub document: VehicleDocument,
    /// The file's text as read.
    pub text: String,
    /// `vehicles/bmp2.toml (embedded)` or the path of the file.
    pub label: String,
}

/// Where `reference` points: `None` for an embedded name, else the path
/// relative to `base_dir` (an absolute path stays as it is).
pub fn resolve(reference: &str, base_dir: &Path) -> Option<PathBuf> {
    if EMBEDDED.contains(&reference) {
        return None;
    }
    Some(base_dir.join(reference))
}

/// Load the vehicle `reference` names, a file path taken relative to
/// `base_dir`.
///
/// # Errors
/// [`VehicleError`] when the file cannot be read or is not a valid vehicle
/// (file, line and field in the message).
pub fn load(reference: &str, base_dir: &Path) -> Result<VehicleSource, VehicleError> {
    let (text, label) = match resolve(reference, base_dir) {
        None => (BMP2_TOML.to_string(), BMP2_FILE_NAME.to_string()),
        Some(path) => (
            input::read_text(&path, FileKind::Toml)?,
            path.display().to_string(),
        ),
    };
    let document = VehicleDocument::from_toml_str(&text, &label)?;
    Ok(VehicleSource {
        document,
        text,
        label,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_names_and_relative_files_resolve() {
        assert_eq!(resolve("bmp2", Path::new("studies")), None);
        assert_eq!(
            resolve("../vehicles/x.toml", Path::new("studies")),
            Some(PathBuf::from("studies/../vehicles/x.toml"))
        );
        assert_eq!(
            resolve("/abs/x.toml", Path::new("studies")),
            Some(PathBuf::from("/abs/x.toml"))
        );
        let v = load("bmp2", Path::new(".")).unwrap();
        assert_eq!(v.label, BMP2_FILE_NAME);
        let e = load("no-such-vehicle.toml", Path::new("/nonexistent")).unwrap_err();
        assert!(e.to_string().contains("no-such-vehicle.toml"), "{e}");
    }
}

//! One module per subcommand.

pub mod calibrate;
pub mod comfort;
pub mod compare;
pub mod course;
pub mod export;
pub mod frf;
pub mod loads;
pub mod matrices;
pub mod modal;
pub mod params;
pub mod plot;
pub mod ride_limit;
pub mod simulate;
pub mod statics;
pub mod study;
pub mod vehicle;

pub use crate::usage::UsageError;

pub use crate::render::grouped;

/// Signed percentage difference `100 (a - b) / b`, formatted.
pub fn pct(a: f64, b: f64) -> String {
    if b == 0.0 {
        "—".into()
    } else {
        format!("{:+.1} %", 100.0 * (a - b) / b)
    }
}

/// 64-bit FNV-1a hash of a file's bytes as 16 hex digits (identifies input
/// files in the outputs), the engine's [`trackride::input::fnv1a64_hex`].
pub use trackride::input::fnv1a64_hex as fnv1a_hex;

/// The vehicle file as the JSON documents (simulate's and the report's
/// `summary.json`) name it.
#[derive(serde::Serialize)]
pub struct VehicleJson<'a> {
    name: &'a str,
    /// As named on the command line (or the embedded default).
    file: &'a str,
    /// [`fnv1a_hex`] of the file's text.
    fnv1a64: String,
    /// [`trackride::study::vehicle_warnings`].
    warnings: Vec<String>,
}

impl<'a> VehicleJson<'a> {
    /// `vehicle`, read from `text` named `file`.
    ///
    /// # Errors
    /// When the modal analysis behind the warnings fails.
    pub fn new(
        vehicle: &'a trackride::Vehicle,
        file: &'a str,
        text: &str,
    ) -> Result<Self, trackride::modal::ModalError> {
        Ok(Self {
            name: &vehicle.name,
            file,
            fnv1a64: fnv1a_hex(text.as_bytes()),
            warnings: trackride::study::vehicle_warnings(vehicle)?,
        })
    }
}

/// Print a `--json` document, pretty, with every object's keys in
/// alphabetical order (see [`pretty_json`]).
pub fn print_json<T: serde::Serialize + ?Sized>(doc: &T) -> anyhow::Result<()> {
    outln!("{}", pretty_json(doc)?);
    Ok(())
}

/// A document as pretty JSON with every object's keys in alphabetical order:
/// it passes through [`serde_json::Value`], whose maps are sorted, so a
/// derived struct prints the same whatever the order of its fields.
///
/// # Errors
/// When the document cannot be serialised (a map with non-string keys).
pub fn pretty_json<T: serde::Serialize + ?Sized>(doc: &T) -> serde_json::Result<String> {
    serde_json::to_string_pretty(&serde_json::to_value(doc)?)
}

//! The exported vehicle, from the two resource files to a ready stepper:
//! the one path both `trackride export fmu` (which writes the files and the
//! description) and the binary at instantiation (which reads them back)
//! take, so the description and the binary cannot disagree.

use thiserror::Error;
use trackride::sim::stepper::Stepper;
use trackride::sim::{SimError, Solver};
use trackride::{Model, Vehicle, VehicleError};

use crate::config::{CONFIG_FILE, FmuConfig, VEHICLE_FILE};
use crate::description::{self, Header, MODEL_IDENTIFIER};
use crate::layout::Layout;

/// Why an FMU cannot be made or instantiated.
#[derive(Debug, Error)]
pub enum FmuError {
    /// The vehicle file is not valid.
    #[error(transparent)]
    Vehicle(#[from] VehicleError),
    /// The settings file is not valid.
    #[error("{file}: {reason}")]
    Config {
        /// The file as named to the user.
        file: String,
        /// What is wrong (field, line).
        reason: String,
    },
    /// The stepper refused the settings (an unknown channel, tolerances out of range).
    #[error(transparent)]
    Sim(#[from] SimError),
    /// An output channel has the name of an input or parameter (the
    /// `road_<station>` channels echo the inputs of that name).
    #[error(
        "the output {name} has the name of an input or parameter of the FMU (the road_* channels are its road inputs)"
    )]
    NameClash {
        /// The name.
        name: String,
    },
    /// A resource file cannot be read.
    #[error("{path}: cannot read: {reason}")]
    Read {
        /// The file.
        path: String,
        /// The system's message.
        reason: String,
    },
    /// The instantiation token is not the one of these resources.
    #[error(
        "instantiationToken {given:?} does not match the resources' {expected:?}: the modelDescription.xml and the resources/ folder come from different exports"
    )]
    Token {
        /// Token the importer passed.
        given: String,
        /// Token of the files read.
        expected: String,
    },
}

/// The vehicle of an FMU, prepared.
#[derive(Clone, Debug)]
pub struct ExportedModel {
    /// The vehicle, validated.
    pub vehicle: Vehicle,
    /// The export settings.
    pub config: FmuConfig,
    /// The stepper at rest at t = 0.
    pub stepper: Stepper,
    /// The variables.
    pub layout: Layout,
    /// [`fnv1a64_hex`] of the vehicle file.
    pub vehicle_hash: String,
    /// The instantiation token: [`fnv1a64_hex`] of the vehicle file, of the
    /// settings file and of the [`Layout`], joined by `-`.
    pub token: String,
    /// Physical warnings about the vehicle file.
    pub warnings: Vec<String>,
    /// The two resource files' text.
    vehicle_text: String,
    config_text: String,
}

impl ExportedModel {
    /// The vehicle of `vehicle_text` (named `vehicle_label` in messages)
    /// with the settings `config_text`.
    ///
    /// # Errors
    /// [`FmuError::Vehicle`] for an invalid vehicle file (with its physical
    /// checks), [`FmuError::Config`] for an invalid settings file,
    /// [`FmuError::Sim`] for an unknown output channel, tolerances out of
    /// range or no static equilibrium; [`FmuError::NameClash`] for an
    /// output named as an input.
    pub fn load(
        vehicle_text: &str,
        vehicle_label: &str,
        config_text: &str,
    ) -> Result<Self, FmuError> {
        let checked = Vehicle::from_toml_str_checked(vehicle_text, vehicle_label)?;
        let config = FmuConfig::from_toml(config_text).map_err(|e| FmuError::Config {
            file: CONFIG_FILE.to_string(),
            reason: e.to_string(),
        })?;
        let vehicle = checked.vehicle;
        let model = Model::from_vehicle(&vehicle);
        let channels: Vec<&str> = config.outputs.iter().map(String::as_str).collect();
        let solver: Solver = config.solver();
        let stepper = Stepper::new(&vehicle, &model, solver, Some(&channels))?;
        let layout = Layout::new(&vehicle, &model, stepper.outputs());
        for (i, v) in layout.variables.iter().enumerate() {
            if layout.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(FmuError::NameClash {
                    name: v.name.clone(),
                });
            }
        }
        let vehicle_hash = fnv1a64_hex(vehicle_text.as_bytes());
        // The vehicle, the settings and the variables (so a binary built
        // from other sources than the exporting `trackride` is refused).
        let token = format!(
            "{vehicle_hash}-{}-{}",
            fnv1a64_hex(config_text.as_bytes()),
            fnv1a64_hex(format!("{layout:?}").as_bytes())
        );
        Ok(Self {
            warnings: checked.warnings.iter().map(ToString::to_string).collect(),
            vehicle,
            config,
            stepper,
            layout,
            vehicle_hash,
            token,
            vehicle_text: vehicle_text.to_string(),
            config_text: config_text.to_string(),
        })
    }

    /// The FMU's files but the binary, `(path in the archive, contents)`:
    /// `modelDescription.xml` and the two resource files.
    pub fn archive_files(&self) -> Vec<(String, Vec<u8>)> {
        vec![
            (
                "modelDescription.xml".into(),
                self.model_description().into_bytes(),
            ),
            (
                format!("resources/{VEHICLE_FILE}"),
                self.vehicle_text.clone().into_bytes(),
            ),
            (
                format!("resources/{CONFIG_FILE}"),
                self.config_text.clone().into_bytes(),
            ),
        ]
    }

    /// The text of `modelDescription.xml`.
    pub fn model_description(&self) -> String {
        description::model_description(
            &self.layout,
            &Header {
                model_name: &self.vehicle.name,
                token: &self.token,
                vehicle_name: &self.vehicle.name,
                vehicle_hash: &self.vehicle_hash,
                speed_kmh: self.config.speed_kmh,
                solver: self.config.solver.as_str(),
            },
        )
    }
}

/// Where the binary of this platform goes in the archive (FMI 3.0 §2.5.1):
/// `binaries/<arch>-<os>/trackride_fmu.<so|dylib|dll>`, or `None` on a
/// platform the standard names no folder for.
pub fn binary_path_in_archive() -> Option<String> {
    let arch = match std::env::consts::ARCH {
        "x86_64" => "x86_64",
        "aarch64" => "aarch64",
        "x86" => "x86",
        _ => return None,
    };
    let (os, ext) = match std::env::consts::OS {
        "linux" => ("linux", "so"),
        "macos" => ("darwin", "dylib"),
        "windows" => ("windows", "dll"),
        _ => return None,
    };
    Some(format!("binaries/{arch}-{os}/{MODEL_IDENTIFIER}.{ext}"))
}

/// The file name cargo gives this crate's shared library on this platform
/// (`libtrackride_fmu.so`, `libtrackride_fmu.dylib`, `trackride_fmu.dll`).
pub fn built_library_name() -> String {
    format!(
        "{}{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// The hash that identifies a vehicle file in trackride's outputs: 64-bit
/// FNV-1a of its bytes as 16 hex digits (as `summary.json`'s `fnv1a64`).
pub use trackride::input::fnv1a64_hex;

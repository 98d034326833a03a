//! What is fixed at export besides the vehicle: the solver, the output
//! channels and the documented speed, kept in the FMU's
//! `resources/trackride-fmu.toml` ([`CONFIG_FILE`]) beside the vehicle file
//! ([`VEHICLE_FILE`]) and read back by the binary at instantiation.

use serde::{Deserialize, Serialize};
use trackride::sim::{NonlinearOptions, Solver, Tolerances};

/// The vehicle file in the FMU's `resources/` folder.
pub const VEHICLE_FILE: &str = "vehicle.toml";

/// The export settings in the FMU's `resources/` folder.
pub const CONFIG_FILE: &str = "trackride-fmu.toml";

/// Which solver `fmi3DoStep` runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverName {
    /// The exact discretisation of the linear model for each communication step.
    Linear,
    /// Adaptive Dormand–Prince 5(4) inside each step, with asymmetric
    /// dampers, lift-off and bump stops, force-law switches located.
    Nonlinear,
}

impl SolverName {
    /// `linear` or `nonlinear`.
    pub fn as_str(self) -> &'static str {
        match self {
            SolverName::Linear => "linear",
            SolverName::Nonlinear => "nonlinear",
        }
    }
}

/// The export settings (the file [`CONFIG_FILE`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuConfig {
    /// Solver of each communication step.
    pub solver: SolverName,
    /// Nonlinear solver: relative tolerance.
    pub rtol: f64,
    /// Nonlinear solver: absolute tolerance (m, rad, m/s, rad/s).
    pub atol: f64,
    /// Nonlinear solver: largest internal step, s.
    pub h_max_s: f64,
    /// The speed the road inputs are meant for, km/h (documentation: the
    /// road comes in through the inputs, the model does not use it).
    pub speed_kmh: f64,
    /// The output channels, as `trackride channels` names them.
    pub outputs: Vec<String>,
}

impl FmuConfig {
    /// The settings for `solver` with the default tolerances of `trackride
    /// simulate`, at `speed_kmh`, giving `outputs`.
    pub fn new(solver: SolverName, speed_kmh: f64, outputs: Vec<String>) -> Self {
        let t = Tolerances::default();
        Self {
            solver,
            rtol: t.rtol,
            atol: t.atol,
            h_max_s: t.h_max_s,
            speed_kmh,
            outputs,
        }
    }

    /// The engine's solver: linear, or nonlinear with every nonlinearity
    /// (as `trackride simulate --solver nonlinear`) and these tolerances.
    pub fn solver(&self) -> Solver {
        match self.solver {
            SolverName::Linear => Solver::Linear,
            SolverName::Nonlinear => Solver::Nonlinear {
                method: trackride::sim::NonlinearMethod::default(),
                options: NonlinearOptions::ALL,
                tolerances: Tolerances {
                    rtol: self.rtol,
                    atol: self.atol,
                    h_max_s: self.h_max_s,
                },
            },
        }
    }

    /// The file's text.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("plain fields serialise");
        format!("# Written by `trackride export fmu`: the FMU's solver and outputs.\n{body}")
    }

    /// Read the file's text.
    ///
    /// # Errors
    /// The TOML error (field, line) when the text is not a valid config.
    pub fn from_toml(text: &str) -> Result<Self, toml::de::Error> {
        toml::from_str(text)
    }
}

//! Who produced a number or a curve, and its colour, fixed for every plot
//! and table of the report and the ride-limit plot.

use plotters::style::RGBColor;
use trackride::study::RunKind;

/// Who produced a number or a curve. Each source has one colour throughout.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// trackride, linear model (exact discretisation).
    Linear,
    /// trackride, nonlinear model (asymmetric dampers, lift-off, bump stops).
    Nonlinear,
    /// The paper's measurements.
    PaperExperimental,
    /// The paper's Simulink model.
    PaperSimulated,
    /// trackride linear with every station on one undelayed input (diagnostic).
    Undelayed,
    /// A measurement set given with `--measured` (section "Experiment vs simulation").
    Measured,
}

impl Source {
    /// Line and marker colour.
    pub fn color(self) -> RGBColor {
        match self {
            Source::Linear => RGBColor(0x1f, 0x77, 0xb4),
            Source::Nonlinear => RGBColor(0xe6, 0x55, 0x0d),
            Source::PaperExperimental => RGBColor(0x22, 0x22, 0x22),
            Source::PaperSimulated => RGBColor(0x1b, 0x9e, 0x77),
            Source::Undelayed => RGBColor(0x8e, 0x44, 0xad),
            // Dark magenta: a thin measured trace stays visible over a wide
            // linear (blue) or nonlinear (orange) one.
            Source::Measured => RGBColor(0x8b, 0x0a, 0x50),
        }
    }

    /// Legend text.
    pub fn label(self) -> &'static str {
        match self {
            Source::Linear => "trackride linear",
            Source::Nonlinear => "trackride nonlinear",
            Source::PaperExperimental => "paper experimental",
            Source::PaperSimulated => "paper simulated",
            Source::Undelayed => "trackride linear, undelayed input (diagnostic)",
            Source::Measured => "measured (the measurement set)",
        }
    }

    /// CSS class of table headers showing this source.
    pub fn css_class(self) -> &'static str {
        match self {
            Source::Linear => "lin",
            Source::Nonlinear => "nl",
            Source::PaperExperimental => "exp",
            Source::PaperSimulated => "sim",
            Source::Undelayed => "diag",
            Source::Measured => "meas",
        }
    }

    /// Whether its curves are dashed.
    pub fn dashed(self) -> bool {
        self == Source::Undelayed
    }

    /// Every source of the paper's study, in legend order (the measured
    /// record has its own key in its section, shown only with `--measured`).
    pub const ALL: [Source; 5] = [
        Source::Linear,
        Source::Nonlinear,
        Source::PaperExperimental,
        Source::PaperSimulated,
        Source::Undelayed,
    ];
}

impl From<RunKind> for Source {
    fn from(k: RunKind) -> Self {
        match k {
            RunKind::Linear => Source::Linear,
            RunKind::Nonlinear => Source::Nonlinear,
            RunKind::Undelayed => Source::Undelayed,
        }
    }
}

//! What a physical check of a vehicle finds ([`crate::physical`]): the
//! finding, its severity and the part of the vehicle file it points at.

/// Whether a finding refuses the vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// The vehicle is physically meaningless: refused.
    Error,
    /// The vehicle is computed, but the user should look at this.
    Warning,
}

/// The part of the vehicle a finding is about (where the file is pointed at).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Subject {
    /// The station layout as a whole.
    Stations,
    /// One station (0-based index in paper order).
    Station(usize),
    /// The suspension spring of a station's suspension type.
    Spring(usize),
    /// The track pad under a station.
    Ground(usize),
    /// The bump travel of a station's suspension type.
    BumpTravel(usize),
    /// The seat spring.
    Seat,
}

/// One physical finding.
#[derive(Clone, Debug, PartialEq)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// What it is about.
    pub subject: Subject,
    /// What is wrong, naming the station or motion, in the file's units.
    pub message: String,
}

impl Finding {
    pub(crate) fn error(subject: Subject, message: String) -> Self {
        Self {
            severity: Severity::Error,
            subject,
            message,
        }
    }

    pub(crate) fn warning(subject: Subject, message: String) -> Self {
        Self {
            severity: Severity::Warning,
            subject,
            message,
        }
    }
}

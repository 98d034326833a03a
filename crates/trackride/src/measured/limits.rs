//! The time bounds every part of a measurement set is checked against: the
//! manifest's start times, offsets and durations ([`super::manifest`]) and
//! each record's time column ([`super::record`]). Both read them from here,
//! so neither imports the other for them.

/// Largest |time| accepted for a start time or an offset, s (a day).
pub const MAX_TIME_S: f64 = 86_400.0;

/// Longest simulation of a comparison, s: the bound of an explicit
/// `simulation.duration_s`, and of the duration the records and the lag
/// bound imply without one (the longest record's end + the lag bound + 1 s).
pub const MAX_DURATION_S: f64 = 3600.0;

//! Signal metrics per channel over a time window (docs/model.md §4.5): peak-to-peak,
//! RMS, max |x|, crest factor, in SI (angular rates in rad/s) and, for
//! accelerations, in g; [`ChannelMetrics::displayed`] gives them in the unit a
//! user is shown.

use crate::dsp::{self, DspError};
use crate::sim::{ChannelKind, Response};
use crate::units::STANDARD_GRAVITY_M_PER_S2;
use serde::Serialize;

/// Shortest metrics window without a warning, s (five periods of a 0.5 Hz
/// hull mode).
pub const SHORT_WINDOW_S: f64 = 10.0;

/// A time window `[start_s, end_s]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Window {
    /// Start, s.
    pub start_s: f64,
    /// End, s.
    pub end_s: f64,
}

impl Window {
    /// The default analysis window of a run: from the front wheel reaching
    /// the course (skipping the run-in) to the end of the run or the rear
    /// wheel leaving the course, whichever is first; the whole run if it ends
    /// before the course.
    pub fn default_for(response: &Response) -> Self {
        let t_end = response.time_s.last().copied().unwrap_or(0.0);
        if response.course_entry_time_s >= t_end {
            // The run ends on the run-in: use all of it (the run warns).
            return Self {
                start_s: 0.0,
                end_s: t_end,
            };
        }
        let start_s = response.course_entry_time_s;
        let end_s = response.course_exit_time_s.min(t_end).max(start_s);
        Self { start_s, end_s }
    }

    /// Length of the window, s.
    pub fn duration_s(&self) -> f64 {
        self.end_s - self.start_s
    }

    /// A warning when the window is shorter than [`SHORT_WINDOW_S`]: its
    /// metrics and spectra say little (a 0.2 s window has a 5 Hz spectral
    /// resolution at best and misses the hull modes below 2 Hz).
    pub fn short_warning(&self) -> Option<String> {
        (self.duration_s() < SHORT_WINDOW_S).then(|| {
            format!(
                "the metrics window {:.2}–{:.2} s is only {:.2} s long (under {SHORT_WINDOW_S} s): its metrics and spectra are unreliable; run longer",
                self.start_s,
                self.end_s,
                self.duration_s()
            )
        })
    }

    /// Sample index range `[i0, i1)` of the window on a time grid.
    pub fn indices(&self, time_s: &[f64]) -> (usize, usize) {
        let i0 = time_s.partition_point(|&t| t < self.start_s - 1e-12);
        let i1 = time_s.partition_point(|&t| t <= self.end_s + 1e-12);
        (i0, i1.max(i0))
    }
}

/// Metrics of one channel.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelMetrics {
    /// Channel name.
    pub name: String,
    /// Unit of the values below (SI, [`ChannelKind::unit`]).
    pub unit: &'static str,
    /// Kind.
    pub kind: ChannelKind,
    /// Statistics over the window.
    pub stats: dsp::SignalStats,
}

impl ChannelMetrics {
    /// Peak-to-peak in g, for accelerations.
    pub fn peak_to_peak_g(&self) -> Option<f64> {
        (self.kind == ChannelKind::Acceleration)
            .then(|| self.stats.peak_to_peak / STANDARD_GRAVITY_M_PER_S2)
    }

    /// The same metrics in [`ChannelKind::display_unit`] (an angular rate in
    /// deg/s): statistics times [`ChannelKind::display_scale`], the crest
    /// factor unchanged.
    pub fn displayed(&self) -> Self {
        Self {
            name: self.name.clone(),
            unit: self.kind.display_unit(),
            kind: self.kind,
            stats: self.stats.scaled(self.kind.display_scale()),
        }
    }

    /// RMS in g, for accelerations.
    pub fn rms_g(&self) -> Option<f64> {
        (self.kind == ChannelKind::Acceleration).then(|| self.stats.rms / STANDARD_GRAVITY_M_PER_S2)
    }
}

/// Metrics of every channel of `response` over `window`.
///
/// # Errors
/// [`DspError::TooShort`] when the window holds fewer than 2 samples.
pub fn channel_metrics(
    response: &Response,
    window: Window,
) -> Result<Vec<ChannelMetrics>, DspError> {
    let (i0, i1) = window.indices(&response.time_s);
    if i1 - i0 < 2 {
        return Err(DspError::TooShort {
            needed: 2,
            got: i1 - i0,
        });
    }
    response
        .channels
        .iter()
        .map(|c| {
            Ok(ChannelMetrics {
                name: c.name.clone(),
                unit: c.unit(),
                kind: c.kind,
                stats: dsp::stats(&c.data[i0..i1])?,
            })
        })
        .collect()
}

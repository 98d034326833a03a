//! Signal metrics per channel over a time window (docs/model.md §4.5): peak-to-peak,
//! RMS, max |x|, crest factor, in SI (angular rates in rad/s) and, for
//! accelerations, in g; [`ChannelMetrics::displayed`] gives them in the unit a
//! user is shown.

use std::ops::ControlFlow;

use crate::dsp::{self, DspError, Psd, StatsAccumulator, WelchAccumulator, WelchConfig};
use crate::sim::{ChannelInfo, ChannelKind, ChannelSink, Response, Rows, RunPlan};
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
        Self::of_run(
            t_end,
            response.course_entry_time_s,
            response.course_exit_time_s,
        )
    }

    /// [`Window::default_for`] a run that is about to start.
    pub fn for_plan(plan: &RunPlan<'_>) -> Self {
        Self::of_run(
            plan.end_s(),
            plan.course_entry_time_s,
            plan.course_exit_time_s,
        )
    }

    /// The default window of a run ending at `t_end_s` whose front wheel
    /// reaches the course at `entry_s` and rear wheel leaves it at `exit_s`.
    fn of_run(t_end_s: f64, entry_s: f64, exit_s: f64) -> Self {
        if entry_s >= t_end_s {
            // The run ends on the run-in: use all of it (the run warns).
            return Self {
                start_s: 0.0,
                end_s: t_end_s,
            };
        }
        let end_s = exit_s.min(t_end_s).max(entry_s);
        Self {
            start_s: entry_s,
            end_s,
        }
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

    /// [`Window::indices`] on the time grid of a run that is about to start.
    pub fn plan_indices(&self, plan: &RunPlan<'_>) -> (usize, usize) {
        let i0 = plan.partition_point(|t| t < self.start_s - 1e-12);
        let i1 = plan.partition_point(|t| t <= self.end_s + 1e-12);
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

/// The part of `rows` inside the sample range `[i0, i1)`: the offset of its
/// first row in `rows` and its length (0 when none is).
pub fn rows_in(rows: &Rows<'_>, (i0, i1): (usize, usize)) -> (usize, usize) {
    let a = i0.clamp(rows.first(), rows.first() + rows.len());
    let b = i1.clamp(rows.first(), rows.first() + rows.len());
    (a - rows.first(), b - a)
}

/// Metrics, and optionally the Welch PSDs of the acceleration and rate
/// channels, computed on the fly as a run streams its rows
/// ([`crate::sim::Simulator::run_to`]): the same values, bit for bit, as
/// [`channel_metrics`] and [`dsp::psd`] over [`Window::default_for`] of the
/// recorded run, in memory independent of the run's length (one
/// [`StatsAccumulator`] a channel, and a Welch segment of samples and of
/// bins for each PSD).
pub struct StreamingMetrics {
    /// Whether to estimate the PSDs.
    with_psd: bool,
    /// Set at the start of the run.
    run: Option<StreamingRun>,
}

/// What [`StreamingMetrics`] accumulates once the run's plan is known.
struct StreamingRun {
    window: Window,
    range: (usize, usize),
    channels: Vec<ChannelInfo>,
    stats: Vec<StatsAccumulator>,
    /// Per channel, its PSD when it is an acceleration or a rate (and PSDs
    /// were asked for).
    welch: Vec<Option<WelchAccumulator>>,
    /// Why the PSDs cannot be estimated (a window too short for them).
    welch_error: Option<DspError>,
}

/// What [`StreamingMetrics::finish`] gives.
pub struct StreamedMetrics {
    /// The window the metrics are over.
    pub window: Window,
    /// Every channel's metrics, in channel order (SI units).
    pub metrics: Vec<ChannelMetrics>,
    /// The PSD of every acceleration and rate channel, in channel order
    /// (none unless asked for).
    pub psd: Vec<(String, ChannelKind, Psd)>,
}

impl StreamingMetrics {
    /// On-the-fly metrics of every channel; with `with_psd`, also the Welch
    /// PSD ([`WelchConfig::default`]) of each acceleration and rate channel.
    pub fn new(with_psd: bool) -> Self {
        Self {
            with_psd,
            run: None,
        }
    }

    /// The metrics of the run streamed.
    ///
    /// # Errors
    /// [`DspError::TooShort`] when the window holds fewer than 2 samples
    /// (as [`channel_metrics`]) or is too short for the PSD segments; the
    /// accumulators' errors (a NaN sample).
    pub fn finish(self) -> Result<StreamedMetrics, DspError> {
        let Some(run) = self.run else {
            return Err(DspError::TooShort { needed: 2, got: 0 });
        };
        let (i0, i1) = run.range;
        if i1 - i0 < 2 {
            return Err(DspError::TooShort {
                needed: 2,
                got: i1 - i0,
            });
        }
        if let Some(e) = run.welch_error {
            return Err(e);
        }
        let mut metrics = Vec::with_capacity(run.channels.len());
        let mut psd = Vec::new();
        for ((c, s), w) in run.channels.iter().zip(&run.stats).zip(run.welch) {
            metrics.push(ChannelMetrics {
                name: c.name.clone(),
                unit: c.kind.unit(),
                kind: c.kind,
                stats: s.finish()?,
            });
            if let Some(w) = w {
                psd.push((c.name.clone(), c.kind, w.finish()?));
            }
        }
        Ok(StreamedMetrics {
            window: run.window,
            metrics,
            psd,
        })
    }
}

/// Whether a channel of this kind has spectra (an acceleration or a rate).
pub fn has_spectra(kind: ChannelKind) -> bool {
    matches!(kind, ChannelKind::Acceleration | ChannelKind::AngularRate)
}

impl ChannelSink for StreamingMetrics {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        let window = Window::for_plan(plan);
        let range = window.plan_indices(plan);
        let n = range.1 - range.0;
        let mut welch_error = None;
        let welch = plan
            .channels
            .iter()
            .map(|c| {
                if !(self.with_psd && has_spectra(c.kind)) || welch_error.is_some() {
                    return None;
                }
                let fs_hz = 1.0 / plan.dt_s;
                WelchAccumulator::new(n, fs_hz, &WelchConfig::default())
                    .map_err(|e| welch_error = Some(e))
                    .ok()
            })
            .collect();
        self.run = Some(StreamingRun {
            window,
            range,
            channels: plan.channels.to_vec(),
            stats: vec![StatsAccumulator::new(); plan.channels.len()],
            welch,
            welch_error,
        });
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        let Some(run) = &mut self.run else {
            return ControlFlow::Continue(());
        };
        let (a, len) = rows_in(rows, run.range);
        if len == 0 {
            return ControlFlow::Continue(());
        }
        for (c, (s, w)) in run.stats.iter_mut().zip(&mut run.welch).enumerate() {
            let x = &rows.column(c)[a..a + len];
            s.extend(x);
            if let Some(w) = w {
                w.extend(x);
            }
        }
        ControlFlow::Continue(())
    }
}

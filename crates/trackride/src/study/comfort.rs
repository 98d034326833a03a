//! Beyond the paper: the ISO 2631-1 evaluation (Wk) of the driver seat and
//! of the hull floor under it on both tracks, and the absorbed power at each
//! (TACOM), over the runs' analysis windows.

use serde::Serialize;

use crate::comfort::{self, ComfortMetrics, Designs, Weighting};

use super::StudyError;
use super::paper_study::Study;
use super::run::{Run, RunKind};
use super::tracks::TrackKey;

/// The evaluated channels: the driver seat and the floor under it.
pub const CHANNELS: [&str; 2] = ["accel_seat", "accel_seat_floor"];

/// The runs evaluated on every track.
pub const RUNS: [RunKind; 2] = [RunKind::Linear, RunKind::Nonlinear];

/// The evaluation of one channel of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComfortEvaluation {
    /// Which track.
    pub track: TrackKey,
    /// The course's name.
    pub course: String,
    /// Which run.
    pub run: RunKind,
    /// The channel (one of [`CHANNELS`]).
    pub channel: &'static str,
    /// ISO 2631-1 metrics with the Wk weighting.
    pub metrics: ComfortMetrics,
    /// Absorbed power, W.
    pub absorbed_power_w: f64,
}

/// ISO 2631-1 metrics (Wk) and absorbed power (W) of one channel of a run
/// over its analysis window; both filters run from the start of the run so
/// their transients are skipped. The Wk filter is designed once per sample
/// rate in `designs`.
///
/// # Errors
/// [`StudyError::MissingChannel`]; [`StudyError::Comfort`] when an
/// evaluation refuses the signal (window shorter than 1 s, sample rate
/// below the absorbed-power filter's).
pub fn evaluate(
    run: &Run,
    channel: &str,
    designs: &mut Designs,
) -> Result<(ComfortMetrics, f64), StudyError> {
    let c = run
        .response
        .channel(channel)
        .ok_or_else(|| StudyError::MissingChannel(channel.to_string()))?;
    let t = &run.response.time_s;
    let fs_hz = 1.0 / (t[1] - t[0]);
    let (i0, i1) = run.indices();
    let wk = designs.filter(Weighting::Wk, fs_hz)?;
    let m = comfort::metrics::evaluate(&c.data, wk, i0..i1)?;
    let p = comfort::absorbed_power::from_signal(&c.data, fs_hz, i0..i1)?;
    Ok((m, p))
}

/// [`evaluate`] for every track of [`TrackKey::ALL`], run of [`RUNS`] and
/// channel of [`CHANNELS`], in that nesting order.
///
/// # Errors
/// As [`evaluate`].
pub fn seat_comfort(s: &Study) -> Result<Vec<ComfortEvaluation>, StudyError> {
    let mut out = Vec::new();
    let mut designs = Designs::new();
    for key in TrackKey::ALL {
        let track = s.track(key);
        for kind in RUNS {
            let run = track.run(kind);
            for channel in CHANNELS {
                let (metrics, absorbed_power_w) = evaluate(run, channel, &mut designs)?;
                out.push(ComfortEvaluation {
                    track: key,
                    course: track.course.name.clone(),
                    run: kind,
                    channel,
                    metrics,
                    absorbed_power_w,
                });
            }
        }
    }
    Ok(out)
}

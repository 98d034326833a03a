//! Spectra of a run's acceleration and rate channels over a window: the
//! Welch PSD, the FFT amplitude spectrum and the dominant frequency.

use serde::Serialize;

use crate::dsp::{self, DspError, Psd, Spectrum, SpectrumPlan, WelchConfig};
use crate::metrics::{Window, has_spectra};
use crate::sim::{ChannelKind, Response};

/// The spectra of one channel.
#[derive(Clone, Debug, Serialize)]
pub struct ChannelSpectra {
    /// Channel name.
    pub name: String,
    /// Unit of the channel's values (SI, [`ChannelKind::unit`]; the PSD is
    /// in its square per Hz).
    pub unit: &'static str,
    /// Kind of the channel (its display unit and scale).
    pub kind: ChannelKind,
    /// Welch PSD ([`WelchConfig::default`]: Hann, 50 % overlap, linear detrend).
    pub psd: Psd,
    /// FFT amplitude spectrum of the whole window (Hann).
    pub amplitude: Spectrum,
    /// [`dominant_frequency`] of the PSD, Hz.
    pub dominant_hz: f64,
}

/// Frequency of the largest PSD bin above DC, Hz (the DC bin only when it
/// is the only one).
pub fn dominant_frequency(p: &Psd) -> f64 {
    crate::measured::compare::dominant_hz(p)
}

/// [`ChannelSpectra`] of every acceleration and angular-rate channel of
/// `r` over `window`, in channel order.
///
/// # Errors
/// [`DspError`] when the window is too short for the Welch segments or the
/// time step is not positive.
pub fn channel_spectra(r: &Response, window: Window) -> Result<Vec<ChannelSpectra>, DspError> {
    let (i0, i1) = window.indices(&r.time_s);
    let fs = 1.0 / (r.time_s[1] - r.time_s[0]);
    let mut plan = SpectrumPlan::new(i1 - i0, fs, dsp::Window::Hann)?;
    let mut out = Vec::new();
    for c in r.channels.iter().filter(|c| has_spectra(c.kind)) {
        out.push(one_channel_spectra(
            &c.name,
            c.kind,
            &c.data[i0..i1],
            fs,
            &mut plan,
        )?);
    }
    Ok(out)
}

/// [`ChannelSpectra`] of one channel's samples `x` over a window (what
/// [`channel_spectra`] computes for each channel) sampled at `fs_hz`, the
/// amplitude spectrum through `plan` (made for `x.len()` samples at
/// `fs_hz`, Hann).
///
/// # Errors
/// [`DspError`] when `x` is too short for the Welch segments or not as
/// long as the plan.
pub fn one_channel_spectra(
    name: &str,
    kind: ChannelKind,
    x: &[f64],
    fs_hz: f64,
    plan: &mut SpectrumPlan,
) -> Result<ChannelSpectra, DspError> {
    let psd = dsp::psd(x, fs_hz, &WelchConfig::default())?;
    let amplitude = plan.amplitude(x)?;
    Ok(ChannelSpectra {
        name: name.to_string(),
        unit: kind.unit(),
        kind,
        dominant_hz: dominant_frequency(&psd),
        psd,
        amplitude,
    })
}

//! The sinks `trackride simulate` streams a run into, so its memory does not
//! grow with the run's length:
//!
//! - [`DataWriter`]: `channels.csv` or `channels.parquet`, row block by row
//!   block, to a temporary file committed at the end;
//! - [`WindowSpill`]: the metrics window's samples of the channels that
//!   need the whole window at once (the spectra's and `--cross`'s), to a
//!   scratch file read back one channel at a time after the run
//!   ([`SpilledWindow`]);
//! - the metrics themselves stream through the engine's
//!   [`trackride::metrics::StreamingMetrics`].
//!
//! The spectra are then computed channel by channel from the spill
//! ([`write_spectra`]), with the same functions and on the same samples as
//! the in-memory reference (`super::spectra`), and written bin block by
//! bin block.

use std::io::Write;
use std::ops::ControlFlow;

use anyhow::{Context, Result};
use trackride::dsp::{self, SpectrumPlan, WelchConfig};
use trackride::metrics::{Window, has_spectra, rows_in};
use trackride::sim::{ChannelInfo, ChannelKind, ChannelSink, Rows, RunPlan};
use trackride::study::spectra::dominant_frequency;

use crate::columnar::{Format, ParquetRows};
use crate::output::{OutputDir, Scratch, StreamedFile, write_f64};

use super::{push_csv_value, push_header};

/// Rows per chunk of a spill, and per block of a spectra file.
const CHUNK: usize = 8192;

/// The file of every recorded channel, CSV or Parquet, written as the run
/// goes. The first I/O error stops the run and is kept.
pub struct DataWriter {
    out: Out,
    /// Each channel's display scale (an angular rate in deg/s).
    scale: Vec<f64>,
    /// The Parquet columns of a block, in display units.
    shown: Vec<Vec<f64>>,
    text: Vec<u8>,
    error: Option<anyhow::Error>,
}

/// Where a [`DataWriter`] writes.
enum Out {
    Csv(Box<StreamedFile>),
    Parquet(Box<ParquetRows<StreamedFile>>),
}

impl DataWriter {
    /// A writer of `channels` into `file`: CSV with its header now, or
    /// Parquet with `settings_json` in its metadata.
    ///
    /// # Errors
    /// When the header cannot be written.
    pub fn new(
        mut file: StreamedFile,
        format: Format,
        channels: &[ChannelInfo],
        settings_json: &str,
    ) -> Result<Self> {
        let out = match format {
            Format::Csv => {
                let mut head = Vec::new();
                push_header(
                    &mut head,
                    "time [s]",
                    channels
                        .iter()
                        .map(|c| (c.name.as_str(), c.kind.display_unit())),
                );
                file.write_all(&head)
                    .with_context(|| format!("{}: cannot write", file.path().display()))?;
                Out::Csv(Box::new(file))
            }
            Format::Parquet => {
                let mut names = vec!["time".to_string()];
                let mut units = vec!["s".to_string()];
                for c in channels {
                    names.push(c.name.clone());
                    units.push(c.kind.display_unit().to_string());
                }
                Out::Parquet(Box::new(ParquetRows::new(
                    file,
                    &names,
                    &units,
                    settings_json,
                )?))
            }
        };
        Ok(Self {
            out,
            scale: channels.iter().map(|c| c.kind.display_scale()).collect(),
            shown: vec![Vec::with_capacity(128); channels.len()],
            text: Vec::new(),
            error: None,
        })
    }

    /// The file, finished (the Parquet footer written), to commit.
    ///
    /// # Errors
    /// The error that stopped the run, or one writing the footer.
    pub fn finish(self) -> Result<StreamedFile> {
        if let Some(e) = self.error {
            return Err(e);
        }
        match self.out {
            Out::Csv(f) => Ok(*f),
            Out::Parquet(p) => p.finish(),
        }
    }

    /// The error that stopped the run, if any.
    pub fn take_error(&mut self) -> Option<anyhow::Error> {
        self.error.take()
    }

    /// Write the rows.
    fn write(&mut self, rows: &Rows<'_>) -> Result<()> {
        match &mut self.out {
            Out::Csv(f) => {
                self.text.clear();
                let mut buf = ryu::Buffer::new();
                for (k, t) in rows.time_s().iter().enumerate() {
                    self.text.extend_from_slice(buf.format(*t).as_bytes());
                    for (c, s) in self.scale.iter().enumerate() {
                        self.text.push(b',');
                        push_csv_value(&mut self.text, &mut buf, rows.column(c)[k] * s);
                    }
                    self.text.push(b'\n');
                }
                f.write_all(&self.text)
                    .with_context(|| format!("{}: cannot write", f.path().display()))
            }
            Out::Parquet(p) => {
                for (c, (v, s)) in self.shown.iter_mut().zip(&self.scale).enumerate() {
                    v.clear();
                    v.extend(rows.column(c).iter().map(|x| x * s));
                }
                let mut cols: Vec<&[f64]> = Vec::with_capacity(self.shown.len() + 1);
                cols.push(rows.time_s());
                cols.extend(self.shown.iter().map(Vec::as_slice));
                p.push(&cols)
            }
        }
    }
}

impl ChannelSink for DataWriter {
    fn start(&mut self, _plan: &RunPlan<'_>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        if self.error.is_some() {
            return ControlFlow::Break(());
        }
        match self.write(rows) {
            Ok(()) => ControlFlow::Continue(()),
            Err(e) => {
                self.error = Some(e);
                ControlFlow::Break(())
            }
        }
    }
}

/// The metrics window's samples of some channels (SI units), spilled to a
/// scratch file in chunks of [`CHUNK`] rows: chunk after chunk, and within
/// a chunk channel after channel.
pub struct WindowSpill {
    file: Option<StreamedFile>,
    /// Indices (in the run's channels) of the channels spilled.
    channels: Vec<usize>,
    range: (usize, usize),
    bufs: Vec<Vec<f64>>,
    error: Option<anyhow::Error>,
}

impl WindowSpill {
    /// A spill of the run's channels at `channels` into `file`.
    pub fn new(file: StreamedFile, channels: Vec<usize>) -> Self {
        Self {
            file: Some(file),
            bufs: vec![Vec::with_capacity(CHUNK); channels.len()],
            channels,
            range: (0, 0),
            error: None,
        }
    }

    /// Write the held chunk.
    fn write_chunk(&mut self) -> Result<()> {
        let Some(f) = &mut self.file else {
            return Ok(());
        };
        for b in &mut self.bufs {
            write_f64(f, b).with_context(|| format!("{}: cannot write", f.path().display()))?;
            b.clear();
        }
        Ok(())
    }

    /// The spilled window, to read back.
    ///
    /// # Errors
    /// The error that stopped the run, or one writing the last chunk.
    pub fn finish(mut self) -> Result<SpilledWindow> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.write_chunk()?;
        let file = self.file.take().expect("finished once").into_scratch()?;
        Ok(SpilledWindow {
            file,
            n_channels: self.channels.len(),
            len: self.range.1 - self.range.0,
        })
    }

    /// The error that stopped the run, if any.
    pub fn take_error(&mut self) -> Option<anyhow::Error> {
        self.error.take()
    }
}

impl ChannelSink for WindowSpill {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        self.range = Window::for_plan(plan).plan_indices(plan);
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        let (a, len) = rows_in(rows, self.range);
        let mut done = 0;
        while done < len {
            let take = (CHUNK - self.bufs.first().map_or(0, Vec::len)).min(len - done);
            for (b, &c) in self.bufs.iter_mut().zip(&self.channels) {
                b.extend_from_slice(&rows.column(c)[a + done..a + done + take]);
            }
            done += take;
            if self.bufs.first().is_some_and(|b| b.len() == CHUNK)
                && let Err(e) = self.write_chunk()
            {
                self.error = Some(e);
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    }
}

/// A [`WindowSpill`] read back one channel at a time.
pub struct SpilledWindow {
    file: Scratch,
    n_channels: usize,
    /// Samples in the window.
    len: usize,
}

impl SpilledWindow {
    /// Samples in the window.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Spilled channel `j`'s samples over the window.
    ///
    /// # Errors
    /// When the scratch file cannot be read.
    pub fn channel(&mut self, j: usize) -> Result<Vec<f64>> {
        let mut x = vec![0.0; self.len];
        let mut start = 0;
        while start < self.len {
            let rows = CHUNK.min(self.len - start);
            let at = (start * self.n_channels + j * rows) as u64;
            self.file.read_f64(at, &mut x[start..start + rows])?;
            start += rows;
        }
        Ok(x)
    }
}

/// Columns of equal length kept in a scratch file, one after the other,
/// read back in row blocks.
struct ColumnStore {
    file: Option<StreamedFile>,
    scratch: Option<Scratch>,
    len: usize,
    n_columns: usize,
}

impl ColumnStore {
    fn new(file: StreamedFile, len: usize) -> Self {
        Self {
            file: Some(file),
            scratch: None,
            len,
            n_columns: 0,
        }
    }

    /// Append a column (of the store's length).
    fn push(&mut self, column: &[f64]) -> Result<()> {
        debug_assert_eq!(column.len(), self.len);
        let f = self.file.as_mut().expect("written before it is read");
        write_f64(f, column).with_context(|| format!("{}: cannot write", f.path().display()))?;
        self.n_columns += 1;
        Ok(())
    }

    /// Rows `start .. start + out[c].len()` of every column.
    fn rows(&mut self, start: usize, out: &mut [Vec<f64>]) -> Result<()> {
        if let Some(f) = self.file.take() {
            self.scratch = Some(f.into_scratch()?);
        }
        let s = self.scratch.as_mut().expect("opened above");
        for (c, col) in out.iter_mut().enumerate() {
            s.read_f64((c * self.len + start) as u64, col)?;
        }
        Ok(())
    }
}

/// What [`write_spectra`] found: each spectral channel's dominant frequency
/// and the PSD's resolution and segment length.
pub struct SpectraSummary {
    pub dominant_hz: Vec<(String, f64)>,
    pub resolution_hz: f64,
    pub segment_len: usize,
}

/// The spectra files being written, to commit.
pub struct SpectraStreams {
    pub psd: StreamedFile,
    pub spectrum: StreamedFile,
}

/// Welch PSD and FFT amplitude spectrum of each spilled channel that has
/// spectra (`spilled[j]` is spilled channel `j`), computed one channel at a
/// time from the spill with the reference's functions ([`dsp::psd`],
/// [`SpectrumPlan::amplitude_into`]), kept in scratch files, then written
/// to `psd.EXT` and `spectrum.EXT` (in display units: an angular rate's
/// amplitude times the display scale `s`, its PSD times `s²`).
///
/// # Errors
/// [`dsp::DspError`] for a window too short; I/O errors.
pub fn write_spectra(
    out: &mut OutputDir,
    format: Format,
    spill: &mut SpilledWindow,
    spilled: &[ChannelInfo],
    fs_hz: f64,
    settings_json: &str,
) -> Result<(SpectraStreams, SpectraSummary)> {
    let n = spill.len();
    let mut plan = SpectrumPlan::new(n, fs_hz, dsp::Window::Hann)?;
    let n_bins = plan.n_bins();
    let mut amplitudes = ColumnStore::new(out.scratch("spectrum.samples")?, n_bins);
    let mut densities: Option<ColumnStore> = None;
    let mut psd_freq = Vec::new();
    let mut summary = SpectraSummary {
        dominant_hz: Vec::new(),
        resolution_hz: 0.0,
        segment_len: 0,
    };
    let mut amp = vec![0.0; n_bins];
    let mut shown: Vec<&ChannelInfo> = Vec::new();
    for (j, c) in spilled.iter().enumerate() {
        if !has_spectra(c.kind) {
            continue;
        }
        let x = spill.channel(j)?;
        let psd = dsp::psd(&x, fs_hz, &WelchConfig::default())?;
        plan.amplitude_into(&x, &mut amp)?;
        drop(x);
        let s = c.kind.display_scale();
        for a in &mut amp {
            *a *= s;
        }
        amplitudes.push(&amp)?;
        let density: Vec<f64> = psd.density.iter().map(|p| p * (s * s)).collect();
        if densities.is_none() {
            summary.resolution_hz = psd.resolution_hz;
            summary.segment_len = psd.segment_len;
            psd_freq = psd.freq_hz.clone();
            densities = Some(ColumnStore::new(out.scratch("psd.samples")?, density.len()));
        }
        if let Some(store) = &mut densities {
            store.push(&density)?;
        }
        summary
            .dominant_hz
            .push((c.name.clone(), dominant_frequency(&psd)));
        shown.push(c);
    }
    drop(amp);
    let names = |what: fn(&str) -> String| -> Vec<(String, String)> {
        shown
            .iter()
            .map(|c| (c.name.clone(), what(c.kind.display_unit())))
            .collect()
    };
    let psd_cols = names(|u| format!("({u})^2/Hz"));
    let amp_cols = names(str::to_string);
    let ext = format.extension();
    let psd_file = out.stream(&format!("psd.{ext}"))?;
    let psd = write_table(
        psd_file,
        format,
        &psd_freq,
        densities.as_mut(),
        &psd_cols,
        settings_json,
    )?;
    let spectrum_file = out.stream(&format!("spectrum.{ext}"))?;
    let spectrum = write_table(
        spectrum_file,
        format,
        plan.freq_hz(),
        (!shown.is_empty()).then_some(&mut amplitudes),
        &amp_cols,
        settings_json,
    )?;
    Ok((SpectraStreams { psd, spectrum }, summary))
}

/// A spectra file: `frequency [Hz]` then the columns of `store` (named
/// with their units), one row per frequency, read in blocks of
/// [`CHUNK`] rows.
fn write_table(
    mut file: StreamedFile,
    format: Format,
    freq_hz: &[f64],
    mut store: Option<&mut ColumnStore>,
    columns: &[(String, String)],
    settings_json: &str,
) -> Result<StreamedFile> {
    let rows = if store.is_some() { freq_hz.len() } else { 0 };
    let mut block: Vec<Vec<f64>> = vec![Vec::new(); columns.len()];
    let mut fill = |start: usize, len: usize, block: &mut [Vec<f64>]| -> Result<()> {
        for b in block.iter_mut() {
            b.resize(len, 0.0);
        }
        match store.as_mut() {
            Some(s) => s.rows(start, block),
            None => Ok(()),
        }
    };
    match format {
        Format::Csv => {
            let mut text = Vec::new();
            push_header(
                &mut text,
                "frequency [Hz]",
                columns.iter().map(|(n, u)| (n.as_str(), u.as_str())),
            );
            let mut buf = ryu::Buffer::new();
            for start in (0..rows).step_by(CHUNK) {
                let len = CHUNK.min(rows - start);
                fill(start, len, &mut block)?;
                for k in 0..len {
                    text.extend_from_slice(buf.format(freq_hz[start + k]).as_bytes());
                    for b in &block {
                        text.push(b',');
                        text.extend_from_slice(buf.format(b[k]).as_bytes());
                    }
                    text.push(b'\n');
                }
                file.write_all(&text)
                    .with_context(|| format!("{}: cannot write", file.path().display()))?;
                text.clear();
            }
            file.write_all(&text)
                .with_context(|| format!("{}: cannot write", file.path().display()))?;
            Ok(file)
        }
        Format::Parquet => {
            let mut names = vec!["frequency".to_string()];
            let mut units = vec!["Hz".to_string()];
            for (n, u) in columns {
                names.push(n.clone());
                units.push(u.clone());
            }
            let mut p = ParquetRows::new(file, &names, &units, settings_json)?;
            for start in (0..rows).step_by(CHUNK) {
                let len = CHUNK.min(rows - start);
                fill(start, len, &mut block)?;
                let mut cols: Vec<&[f64]> = vec![&freq_hz[start..start + len]];
                cols.extend(block.iter().map(Vec::as_slice));
                p.push(&cols)?;
            }
            p.finish()
        }
    }
}

/// The indices of the channels a run spills: those with spectra, and those
/// named by a `--cross` pair.
pub fn spilled_channels(channels: &[ChannelInfo], cross: &[(String, String)]) -> Vec<usize> {
    (0..channels.len())
        .filter(|&i| {
            let c = &channels[i];
            has_spectra(c.kind) || cross.iter().any(|(a, b)| *a == c.name || *b == c.name)
        })
        .collect()
}

/// Channel `name`'s window samples from the spill, in its display unit.
///
/// # Errors
/// When it was not spilled or cannot be read.
pub fn spilled_shown(
    spill: &mut SpilledWindow,
    spilled: &[ChannelInfo],
    name: &str,
) -> Result<(Vec<f64>, ChannelKind)> {
    let j = spilled
        .iter()
        .position(|c| c.name == name)
        .ok_or_else(|| anyhow::anyhow!("channel `{name}` was not recorded"))?;
    let kind = spilled[j].kind;
    let x = spill.channel(j)?;
    Ok((x.iter().map(|&v| kind.to_display(v)).collect(), kind))
}

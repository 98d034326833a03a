//! The sink of a run handed to numpy: every channel in one buffer, channel
//! after channel (`data[c n + k]` is sample `k` of channel `c`), which
//! becomes one `(channels, n)` array whose rows are the channels' arrays;
//! and each channel's statistics over the run's analysis window, taken as
//! the blocks arrive, while they are in cache.
//!
//! One large allocation instead of one per channel, on huge pages or reused
//! ([`buffer::take`]): every sample of it is written, so a reused buffer's
//! old samples never show (a run that stops early is refused).
//!
//! The statistics are those of [`trackride::dsp::stats`] over
//! [`Window::for_plan`], bit for bit ([`StatsAccumulator`] gives the same
//! sums however the samples are cut): about 3 ms of a 60 s run with every
//! channel, against 8.6 ms over the finished (no longer cached) buffer.
//! (Taking them on a second thread, the block ranges sent over a channel,
//! measured slower: 52 ms a run against 47 ms.)

use std::ops::ControlFlow;

use pyo3::prelude::*;
use trackride::dsp::StatsAccumulator;
use trackride::metrics::Window;
use trackride::sim::{ChannelInfo, ChannelSink, Rows, RunPlan};

use crate::buffer;
use crate::errors::SimulationError;

/// The sink; see the [module docs](self).
pub struct Columns {
    /// Output times, s.
    pub time_s: Vec<f64>,
    /// The samples, `channels × n` row-major.
    pub data: Vec<f64>,
    n: usize,
    /// The recorded channels.
    pub info: Vec<ChannelInfo>,
    /// The run's analysis window ([`Window::for_plan`]).
    pub window: Window,
    /// Its sample range `[i0, i1)`.
    pub window_i: (usize, usize),
    /// Each channel's statistics over the window so far.
    pub stats: Vec<StatsAccumulator>,
}

impl Columns {
    /// A sink for a run that has not started.
    pub fn new() -> Self {
        Self {
            time_s: Vec::new(),
            data: Vec::new(),
            n: 0,
            info: Vec::new(),
            window: Window {
                start_s: 0.0,
                end_s: 0.0,
            },
            window_i: (0, 0),
            stats: Vec::new(),
        }
    }

    /// A run that stopped early would leave zeros: refuse it.
    ///
    /// # Errors
    /// `SimulationError` when fewer samples came than the run planned.
    pub fn check_complete(&self) -> PyResult<()> {
        if self.time_s.len() == self.n {
            Ok(())
        } else {
            Err(SimulationError::new_err(format!(
                "the run made {} of its {} samples",
                self.time_s.len(),
                self.n
            )))
        }
    }
}

impl ChannelSink for Columns {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        self.n = plan.n_samples;
        self.info = plan.channels.to_vec();
        self.time_s = Vec::with_capacity(self.n);
        self.data = buffer::take(self.n * self.info.len());
        self.window = Window::for_plan(plan);
        self.window_i = self.window.plan_indices(plan);
        self.stats = vec![StatsAccumulator::new(); self.info.len()];
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        let (k0, len) = (rows.first(), rows.len());
        if k0 + len > self.n {
            return ControlFlow::Break(());
        }
        self.time_s.extend_from_slice(rows.time_s());
        // The rows inside the analysis window, as offsets into the block.
        let (i0, i1) = self.window_i;
        let (a, b) = (i0.clamp(k0, k0 + len) - k0, i1.clamp(k0, k0 + len) - k0);
        for (c, acc) in self.stats.iter_mut().enumerate() {
            let column = rows.column(c);
            let at = c * self.n + k0;
            self.data[at..at + len].copy_from_slice(column);
            if a < b {
                acc.extend(&column[a..b]);
            }
        }
        ControlFlow::Continue(())
    }
}

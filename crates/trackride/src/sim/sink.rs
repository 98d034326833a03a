//! Where a run's samples go: the [`ChannelSink`] a time march pushes every
//! block of output rows to as it goes, and [`Recording`], the sink that
//! keeps them all in memory (what [`super::Simulator::run`] returns).
//!
//! A run of `n` samples at step `Δt` has the time grid `t_k = k Δt`,
//! `k = 0 … n − 1`, known before it starts ([`RunPlan`]); a sink sees the
//! rows in order, in blocks of up to 128 samples, so a sink that
//! writes or reduces them (a file writer, on-the-fly metrics) needs memory
//! independent of the run's length.

use std::ops::ControlFlow;

use super::channels::{Channel, ChannelKind};

/// What a recorded channel is, without its samples.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelInfo {
    /// Machine name, e.g. `accel_hull_cg`.
    pub name: String,
    /// What it measures.
    pub description: String,
    /// Kind (and so unit: SI, [`ChannelKind::unit`]).
    pub kind: ChannelKind,
}

/// A run as it is about to start: its channels, its time grid and where the
/// vehicle meets the course.
#[derive(Clone, Copy, Debug)]
pub struct RunPlan<'a> {
    /// The channels, in the order of [`Rows::column`].
    pub channels: &'a [ChannelInfo],
    /// Samples the run makes, `n`.
    pub n_samples: usize,
    /// Output step `Δt`, s.
    pub dt_s: f64,
    /// Time the front wheel reaches the course start, s.
    pub course_entry_time_s: f64,
    /// Time the rear wheel leaves the course end, s.
    pub course_exit_time_s: f64,
}

impl RunPlan<'_> {
    /// Time of sample `k`, `t_k = k Δt`, s (the value the run records).
    pub fn time_s(&self, k: usize) -> f64 {
        k as f64 * self.dt_s
    }

    /// Time of the last sample, s (0 for a run of no sample).
    pub fn end_s(&self) -> f64 {
        self.time_s(self.n_samples.saturating_sub(1))
    }

    /// The first sample index `k` in `0..n` whose time is not `below`:
    /// [`slice::partition_point`] of `t_k` on the grid, without making it.
    pub fn partition_point(&self, below: impl Fn(f64) -> bool) -> usize {
        let (mut lo, mut hi) = (0, self.n_samples);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if below(self.time_s(mid)) {
                lo = mid + 1;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// Consecutive output rows: samples `first … first + len − 1` of every
/// channel.
#[derive(Clone, Copy, Debug)]
pub struct Rows<'a> {
    pub(crate) first: usize,
    pub(crate) time_s: &'a [f64],
    /// Channel after channel, `stride` apart.
    pub(crate) values: &'a [f64],
    pub(crate) stride: usize,
}

impl<'a> Rows<'a> {
    /// Rows of `columns` (each as long as `time_s`), the first being sample
    /// `first` of the run: for a sink's tests, or to replay a recording.
    ///
    /// # Panics
    /// When a column's length differs from `time_s`'s.
    pub fn from_columns(first: usize, time_s: &'a [f64], columns: &'a [f64]) -> Self {
        let stride = time_s.len();
        assert!(
            columns.len() % stride.max(1) == 0 && (stride > 0 || columns.is_empty()),
            "each column must be as long as time_s"
        );
        Self {
            first,
            time_s,
            values: columns,
            stride,
        }
    }

    /// Index in the run of the first row.
    pub fn first(&self) -> usize {
        self.first
    }

    /// Rows held.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether no row is held.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// The rows' times, s.
    pub fn time_s(&self) -> &'a [f64] {
        self.time_s
    }

    /// Channel `c`'s samples over the rows, in its SI unit.
    pub fn column(&self, c: usize) -> &'a [f64] {
        let start = c * self.stride;
        &self.values[start..start + self.time_s.len()]
    }
}

/// What a run pushes its output rows to, as the time march makes them.
///
/// The march calls [`ChannelSink::start`] once, then [`ChannelSink::push`]
/// with every block of rows in order. Either may answer
/// [`ControlFlow::Break`] to stop the run (a file that cannot be written):
/// the run then ends with [`super::SimError::Stopped`] and the sink keeps
/// its own reason.
pub trait ChannelSink {
    /// The run is about to start.
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()>;

    /// The next rows.
    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()>;
}

/// Several sinks fed the same rows, in order (stops when one stops).
pub struct Fanout<'a>(pub Vec<&'a mut dyn ChannelSink>);

impl ChannelSink for Fanout<'_> {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        for s in &mut self.0 {
            s.start(plan)?;
        }
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        for s in &mut self.0 {
            s.push(rows)?;
        }
        ControlFlow::Continue(())
    }
}

/// The sink that keeps every sample in memory: the time grid and one
/// [`Channel`] per recorded channel.
#[derive(Debug, Default)]
pub struct Recording {
    /// Output times, s.
    pub time_s: Vec<f64>,
    /// The channels, each on `time_s`.
    pub channels: Vec<Channel>,
    /// Sample buffers of an earlier run, reused.
    spare: Vec<Vec<f64>>,
}

impl Recording {
    /// An empty recording.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty recording that reuses the sample buffers of `time_s` and
    /// `channels` (emptied, their capacity kept) before allocating new ones.
    pub fn reusing(time_s: Vec<f64>, channels: Vec<Channel>) -> Self {
        let mut spare: Vec<Vec<f64>> = channels.into_iter().map(|c| c.data).collect();
        spare.push(time_s);
        Self {
            time_s: Vec::new(),
            channels: Vec::new(),
            spare,
        }
    }

    /// A buffer for `n` samples, reused when one is spare.
    fn buffer(&mut self, n: usize) -> Vec<f64> {
        match self.spare.pop() {
            Some(mut v) => {
                v.clear();
                v.reserve(n);
                v
            }
            None => Vec::with_capacity(n),
        }
    }
}

impl ChannelSink for Recording {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        let n = plan.n_samples;
        self.time_s = self.buffer(n);
        self.channels = Vec::with_capacity(plan.channels.len());
        for info in plan.channels {
            let data = self.buffer(n);
            self.channels.push(Channel {
                name: info.name.clone(),
                description: info.description.clone(),
                kind: info.kind,
                data,
            });
        }
        self.spare = Vec::new();
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        self.time_s.extend_from_slice(rows.time_s());
        for (c, ch) in self.channels.iter_mut().enumerate() {
            ch.data.extend_from_slice(rows.column(c));
        }
        ControlFlow::Continue(())
    }
}

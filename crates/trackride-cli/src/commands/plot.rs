//! `--plot FILE.svg` of `simulate`, `frf`, `modal` and `comfort`: a quick
//! look at what the command computed, drawn with the report's charts
//! ([`crate::render::plots::XyPlot`]) into one self-contained SVG file.
//!
//! The file is written atomically and starts with [`MARK`], so that a rerun
//! replaces a plot trackride wrote but never a file it did not.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use plotters::style::RGBColor;
use trackride::sim::{ChannelKind, ChannelSink, Rows, RunPlan};

use crate::output::write_atomic;
use crate::render::plots::{XyPlot, palette};

/// The first line of every quick-look plot: what marks it as trackride's.
pub const MARK: &str = "<!-- trackride quick-look plot -->";

/// Colours of the curves of one plot, in order.
pub const COLORS: [RGBColor; 6] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xe6, 0x55, 0x0d),
    RGBColor(0x1b, 0x9e, 0x77),
    RGBColor(0x8e, 0x44, 0xad),
    palette::INK,
    RGBColor(0xd6, 0x27, 0x28),
];

/// `--plot FILE.svg`.
#[derive(Args, Clone, Debug)]
pub struct PlotArg {
    /// Also draw a quick-look plot into FILE.svg (replaces only a plot
    /// trackride wrote).
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
}

impl PlotArg {
    /// Refuse a target that cannot or must not be written, before any work:
    /// not `.svg`, a folder, in a folder that does not exist, or an existing
    /// file trackride did not write.
    ///
    /// # Errors
    /// [`crate::usage::UsageError`] naming `--plot`.
    pub fn check(&self) -> Result<()> {
        let Some(path) = &self.plot else {
            return Ok(());
        };
        check_target(path, false)
    }

    /// Write `svg` (a chart or [`stack`]ed charts) to the `--plot` file,
    /// when given; returns its path.
    ///
    /// # Errors
    /// When the file cannot be written.
    pub fn write(&self, svg: &str) -> Result<Option<PathBuf>> {
        let Some(path) = &self.plot else {
            return Ok(None);
        };
        write_plot(path, svg).map(Some)
    }
}

/// Refuse `--plot PATH` that is not an `.svg` name, is a folder, sits in a
/// folder that does not exist, or (without `force`) is a file trackride
/// did not write.
///
/// # Errors
/// [`crate::usage::UsageError`] naming `--plot`.
pub fn check_target(path: &Path, force: bool) -> Result<()> {
    if path.is_dir() {
        usage_bail!("--plot {}: is a folder", path.display());
    }
    if path
        .extension()
        .is_none_or(|e| !e.eq_ignore_ascii_case("svg"))
    {
        usage_bail!("--plot {}: a plot's name ends in .svg", path.display());
    }
    crate::output::check_parent_folder("--plot", path)?;
    if path.exists() && !force && !written_by_trackride(path) {
        usage_bail!(
            "--plot {}: file exists and trackride did not write it; choose another name or remove it",
            path.display()
        );
    }
    Ok(())
}

/// Whether `path` is a regular file that starts with [`MARK`].
fn written_by_trackride(path: &Path) -> bool {
    use std::io::Read;
    let Ok(meta) = std::fs::symlink_metadata(path) else {
        return false;
    };
    if !meta.is_file() {
        return false;
    }
    let mut head = vec![0u8; MARK.len()];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == MARK.as_bytes()
}

/// Write `svg` after [`MARK`] to `path`, atomically.
///
/// # Errors
/// When the file cannot be written.
pub fn write_plot(path: &Path, svg: &str) -> Result<PathBuf> {
    // Plotters writes no XML declaration, which would have to come first.
    let text = format!("{MARK}\n{}", svg.trim_start());
    write_atomic(path, text.as_bytes()).with_context(|| format!("--plot {}", path.display()))
}

/// The `width` and `height` attributes of an `<svg …>` start tag, px.
fn svg_size(svg: &str) -> Option<(f64, f64)> {
    let start = svg.find("<svg")?;
    let tag = &svg[start..start + svg[start..].find('>')?];
    let attr = |name: &str| -> Option<f64> {
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        let end = at + tag[at..].find('"')?;
        tag[at..end].trim_end_matches("px").parse().ok()
    };
    Some((attr("width")?, attr("height")?))
}

/// Charts (each a rendered `<svg>`) one under the other in one `<svg>`.
///
/// # Errors
/// When a chart has no width and height.
pub fn stack(charts: &[String]) -> Result<String> {
    let mut width = 0.0f64;
    let mut y = 0.0;
    let mut inner = String::new();
    for c in charts {
        let (w, h) = svg_size(c).context("a chart without width and height")?;
        let at = c.find("<svg").unwrap_or(0);
        inner.push_str(&format!("<g transform=\"translate(0,{y})\">\n"));
        inner.push_str(&c[at..]);
        inner.push_str("\n</g>\n");
        width = width.max(w);
        y += h;
    }
    Ok(format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{y}\" viewBox=\"0 0 {width} {y}\">\n{inner}</svg>\n"
    ))
}

/// A kept channel: its name, kind and `(t, value)` points in SI.
pub type Trace = (String, ChannelKind, Vec<(f64, f64)>);

/// A run's channels kept for a plot as it goes: per channel the minimum and
/// maximum of each of `buckets` equal stretches of the run, in time order
/// (what [`crate::render::plots::decimate_minmax`] keeps of a recorded
/// channel), so memory does not grow with the run.
pub struct TraceSink {
    /// Names of the channels to keep.
    wanted: Vec<String>,
    buckets: usize,
    /// Filled by `start`: the plan's column of each kept channel, and its kind.
    columns: Vec<(usize, ChannelKind)>,
    n: usize,
    /// The bucket being filled, and where it started.
    bucket: usize,
    /// Per kept channel: (index, time, value) of the bucket's min and max.
    extremes: Vec<[(usize, f64, f64); 2]>,
    /// Per kept channel, the points so far.
    points: Vec<Vec<(f64, f64)>>,
}

impl TraceSink {
    /// Keep `wanted` (those the run records) in `buckets` buckets.
    pub fn new(wanted: Vec<String>, buckets: usize) -> Self {
        Self {
            wanted,
            buckets: buckets.max(1),
            columns: Vec::new(),
            n: 0,
            bucket: 0,
            extremes: Vec::new(),
            points: Vec::new(),
        }
    }

    /// The bucket of sample `k`: the `b` with `b n / B ≤ k < (b + 1) n / B`.
    fn bucket_of(&self, k: usize) -> usize {
        // The largest b with b·n/B ≤ k (integer division as decimate_minmax).
        let mut b = (k * self.buckets) / self.n.max(1);
        while b + 1 < self.buckets && (b + 1) * self.n / self.buckets <= k {
            b += 1;
        }
        while b > 0 && b * self.n / self.buckets > k {
            b -= 1;
        }
        b
    }

    /// Close the bucket being filled: its min and max, in time order.
    fn flush(&mut self) {
        for (c, ex) in self.extremes.iter().enumerate() {
            let [lo, hi] = *ex;
            if lo.0 == usize::MAX {
                continue;
            }
            let (a, b) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
            self.points[c].push((a.1, a.2));
            if b.0 != a.0 {
                self.points[c].push((b.1, b.2));
            }
        }
        for ex in &mut self.extremes {
            *ex = [(usize::MAX, 0.0, 0.0); 2];
        }
    }

    /// The kept channels: name, kind and points in SI, `(t, value)`.
    pub fn finish(mut self) -> Vec<Trace> {
        self.flush();
        let names = self.wanted.clone();
        self.columns
            .iter()
            .zip(self.points)
            .zip(names)
            .map(|((&(_, kind), pts), name)| (name, kind, pts))
            .collect()
    }
}

impl ChannelSink for TraceSink {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        self.wanted
            .retain(|w| plan.channels.iter().any(|c| &c.name == w));
        self.columns = self
            .wanted
            .iter()
            .filter_map(|w| {
                plan.channels
                    .iter()
                    .position(|c| &c.name == w)
                    .map(|i| (i, plan.channels[i].kind))
            })
            .collect();
        self.n = plan.n_samples;
        // Short runs keep every sample.
        if self.n <= 2 * self.buckets {
            self.buckets = self.n.max(1);
        }
        self.bucket = 0;
        self.extremes = vec![[(usize::MAX, 0.0, 0.0); 2]; self.columns.len()];
        self.points = vec![Vec::with_capacity(2 * self.buckets + 2); self.columns.len()];
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        for (r, &t_r) in rows.time_s().iter().enumerate() {
            let k = rows.first() + r;
            let b = self.bucket_of(k);
            if b != self.bucket {
                self.flush();
                self.bucket = b;
            }
            for (c, &(col, _)) in self.columns.iter().enumerate() {
                let y = rows.column(col)[r];
                let ex = &mut self.extremes[c];
                if ex[0].0 == usize::MAX {
                    *ex = [(k, t_r, y); 2];
                    continue;
                }
                // Strictly below / above: the first extreme of a bucket
                // wins ties, as in decimate_minmax.
                if y < ex[0].2 {
                    ex[0] = (k, t_r, y);
                }
                if y > ex[1].2 {
                    ex[1] = (k, t_r, y);
                }
            }
        }
        ControlFlow::Continue(())
    }
}

/// The channels a `simulate --plot` draws: those of `--channels` (up to
/// four), else the hull CG and the seat accelerations.
pub fn simulate_channels(selected: Option<&[&str]>) -> Vec<String> {
    match selected {
        Some(s) if !s.is_empty() => s.iter().take(4).map(|n| n.to_string()).collect(),
        _ => vec!["accel_hull_cg".into(), "accel_seat".into()],
    }
}

/// `simulate --plot`: the kept channels against time, one chart per unit
/// (stacked), the metrics window marked.
///
/// # Errors
/// When a chart cannot be drawn.
pub fn simulate_svg(title: &str, traces: &[Trace], window: (f64, f64)) -> Result<String> {
    let mut kinds: Vec<ChannelKind> = Vec::new();
    for (_, k, _) in traces {
        if !kinds.contains(k) {
            kinds.push(*k);
        }
    }
    let mut charts = Vec::new();
    for (i, kind) in kinds.iter().enumerate() {
        let mut p = XyPlot::new(
            &format!("plot-simulate-{i}"),
            if i == 0 { title } else { "" },
            "time [s]",
            &format!("{} [{}]", kind_label(*kind), kind.display_unit()),
        );
        p.size = (900, 340);
        for (c, (name, k, pts)) in traces.iter().enumerate() {
            if k != kind {
                continue;
            }
            let shown: Vec<(f64, f64)> = pts.iter().map(|&(t, y)| (t, k.to_display(y))).collect();
            p.series.push(
                crate::render::plots::Series::new(name, COLORS[c % COLORS.len()], shown).width(1),
            );
        }
        p.vlines.push(crate::render::plots::VLine {
            label: format!("metrics window {:.2}–{:.2} s", window.0, window.1),
            color: palette::GHOST,
            x: window.0,
        });
        charts.push(p.render()?);
    }
    stack(&charts)
}

/// What a kind of channel measures, for an axis label.
fn kind_label(kind: ChannelKind) -> &'static str {
    match kind {
        ChannelKind::Acceleration => "acceleration",
        ChannelKind::AngularRate => "angular rate",
        ChannelKind::Displacement => "displacement",
        ChannelKind::Force => "force",
        ChannelKind::State => "state",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::plots::decimate_minmax;

    /// Feed `y` (one channel) through the sink in blocks of `block` rows.
    fn streamed(y: &[f64], buckets: usize, block: usize) -> Vec<(f64, f64)> {
        let t: Vec<f64> = (0..y.len()).map(|k| k as f64 * 0.01).collect();
        let info = [trackride::sim::ChannelInfo {
            name: "x".into(),
            description: String::new(),
            kind: ChannelKind::Acceleration,
        }];
        let plan = RunPlan {
            channels: &info,
            n_samples: y.len(),
            dt_s: 0.01,
            course_entry_time_s: 0.0,
            course_exit_time_s: 1.0,
        };
        let mut s = TraceSink::new(vec!["x".into(), "absent".into()], buckets);
        let _ = s.start(&plan);
        let mut first = 0;
        while first < y.len() {
            let end = (first + block).min(y.len());
            let rows = Rows::from_columns(first, &t[first..end], &y[first..end]);
            let _ = s.push(&rows);
            first = end;
        }
        let out = s.finish();
        assert_eq!(out.len(), 1, "only the recorded channel is kept");
        out.into_iter().next().unwrap().2
    }

    #[test]
    fn the_streamed_trace_is_the_recorded_decimation() {
        // A signal with ties, spikes and plateaus.
        let y: Vec<f64> = (0..10_007)
            .map(|k| {
                let x = k as f64;
                (x * 0.013).sin() + if k % 997 == 0 { 3.0 } else { 0.0 } + (x / 500.0).floor() * 0.1
            })
            .collect();
        let t: Vec<f64> = (0..y.len()).map(|k| k as f64 * 0.01).collect();
        for (buckets, block) in [(800, 128), (333, 7), (1, 128), (10_000, 50)] {
            assert_eq!(
                streamed(&y, buckets, block),
                decimate_minmax(&t, &y, buckets),
                "{buckets} buckets, blocks of {block}"
            );
        }
        // A run shorter than two samples a bucket keeps every sample.
        let short = &y[..100];
        assert_eq!(
            streamed(short, 800, 16),
            decimate_minmax(&t[..100], short, 800)
        );
    }

    #[test]
    fn stacked_charts_keep_their_sizes() {
        let a = "<svg width=\"620\" height=\"360\" viewBox=\"0 0 620 360\"><g/></svg>".to_string();
        let b = "<svg width=\"900px\" height=\"100\"><g/></svg>".to_string();
        let s = stack(&[a, b]).unwrap();
        assert!(
            s.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"460\""),
            "{s}"
        );
        assert!(s.contains("translate(0,360)"));
        assert!(stack(&["<svg><g/></svg>".to_string()]).is_err());
    }

    #[test]
    fn only_trackride_plots_are_replaced() {
        let dir = std::env::temp_dir().join(format!("trackride-plot-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let ours = dir.join("ours.svg");
        write_plot(&ours, "<svg width=\"1\" height=\"1\"></svg>").unwrap();
        assert!(check_target(&ours, false).is_ok());
        let theirs = dir.join("theirs.svg");
        std::fs::write(&theirs, "<svg/>").unwrap();
        let e = check_target(&theirs, false).unwrap_err().to_string();
        assert!(e.contains("trackride did not write it"), "{e}");
        assert!(check_target(&theirs, true).is_ok());
        assert!(check_target(&dir.join("x.png"), false).is_err());
        assert!(check_target(&dir, false).is_err());
        assert!(check_target(&dir.join("no/x.svg"), false).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

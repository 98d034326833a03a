//! Progress of a long study on stderr: a bar with rate and ETA on a
//! terminal, a plain line now and then when stderr is piped or logged.

use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Seconds between plain progress lines.
const LINE_EVERY: Duration = Duration::from_secs(10);

/// Progress over `total` variants.
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
    plain: Option<Mutex<Plain>>,
    total: usize,
}

struct Plain {
    done: usize,
    start: Instant,
    last: Instant,
    /// Variants done before this run (a resumed study).
    before: usize,
}

impl Progress {
    /// Progress over `total` variants of which `done` were finished before.
    /// `quiet` shows nothing.
    pub fn new(total: usize, done: usize, quiet: bool) -> Self {
        if quiet {
            return Self {
                bar: None,
                plain: None,
                total,
            };
        }
        if std::io::stderr().is_terminal() {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "{spinner} study [{bar:30}] {pos}/{len} variants  {per_sec}  ETA {eta}",
                )
                .expect("valid template")
                .progress_chars("=> "),
            );
            b.set_position(done as u64);
            b.reset_eta();
            b.enable_steady_tick(Duration::from_millis(120));
            return Self {
                bar: Some(b),
                plain: None,
                total,
            };
        }
        let now = Instant::now();
        Self {
            bar: None,
            plain: Some(Mutex::new(Plain {
                done,
                start: now,
                last: now,
                before: done,
            })),
            total,
        }
    }

    /// One more variant done.
    pub fn inc(&self) {
        if let Some(b) = &self.bar {
            b.inc(1);
        }
        if let Some(p) = &self.plain {
            let mut p = p.lock().unwrap_or_else(|e| e.into_inner());
            p.done += 1;
            let now = Instant::now();
            if now.duration_since(p.last) >= LINE_EVERY || p.done == self.total {
                p.last = now;
                let elapsed = now.duration_since(p.start).as_secs_f64();
                let rate = (p.done - p.before) as f64 / elapsed.max(1e-9);
                let left = (self.total - p.done) as f64 / rate.max(1e-9);
                eprintln!(
                    "study: {} of {} variants ({:.0} %), {rate:.1} per s, about {left:.0} s left",
                    p.done,
                    self.total,
                    100.0 * p.done as f64 / self.total.max(1) as f64
                );
            }
        }
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

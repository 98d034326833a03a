//! Streamed runs ([`Simulator::run_to`] into a [`ChannelSink`]) against the
//! in-memory reference ([`Simulator::run`] → [`Response`], then
//! [`metrics::channel_metrics`] and [`dsp::psd`] over the window): the same
//! rows, metrics and PSDs, bit for bit.

use std::ops::ControlFlow;

use trackride::dsp::{self, StatsAccumulator, WelchAccumulator, WelchConfig};
use trackride::metrics::{self, StreamingMetrics, Window, has_spectra};
use trackride::sim::{
    ChannelSink, Fanout, NonlinearOptions, Recording, Response, RoadInput, Rows, RunPlan, SimError,
    Simulator, Solver, Tolerances,
};
use trackride::terrain::Course;
use trackride::{Model, Vehicle};

fn nonlinear() -> Solver {
    Solver::Nonlinear {
        method: trackride::sim::NonlinearMethod::Dopri5,
        options: NonlinearOptions::ALL,
        tolerances: Tolerances::default(),
    }
}

/// The reference run and the streamed one (a recording and the metrics).
fn both(
    course: &str,
    speed_kmh: f64,
    duration_s: f64,
    solver: Solver,
) -> (Response, Recording, metrics::StreamedMetrics) {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin(course).unwrap();
    let speed = speed_kmh / 3.6;
    let sim = Simulator::new(&vehicle, &model, 1e-3, solver, None).unwrap();
    let road = RoadInput::new(&vehicle, &course, speed);
    let reference = sim.run(&road, speed, duration_s, &mut |_| {}).unwrap();
    let mut rec = Recording::new();
    let mut m = StreamingMetrics::new(true);
    let report = sim
        .run_to(
            &road,
            speed,
            duration_s,
            &mut Fanout(vec![&mut rec, &mut m]),
            &mut |_| {},
        )
        .unwrap();
    assert_eq!(report.samples, reference.time_s.len());
    assert_eq!(report.warnings, reference.warnings);
    (reference, rec, m.finish().unwrap())
}

/// The streamed metrics and PSDs equal the reference's exactly.
fn check_metrics(reference: &Response, streamed: &metrics::StreamedMetrics) {
    let window = Window::default_for(reference);
    assert_eq!(streamed.window, window);
    let want = metrics::channel_metrics(reference, window).unwrap();
    assert_eq!(streamed.metrics, want);
    let (i0, i1) = window.indices(&reference.time_s);
    let fs = 1.0 / (reference.time_s[1] - reference.time_s[0]);
    let spectral: Vec<_> = reference
        .channels
        .iter()
        .filter(|c| has_spectra(c.kind))
        .collect();
    assert!(!spectral.is_empty());
    assert_eq!(streamed.psd.len(), spectral.len());
    for (c, (name, kind, psd)) in spectral.iter().zip(&streamed.psd) {
        assert_eq!(&c.name, name);
        assert_eq!(c.kind, *kind);
        let want = dsp::psd(&c.data[i0..i1], fs, &WelchConfig::default()).unwrap();
        assert_eq!(*psd, want, "{name}");
    }
}

#[test]
fn a_streamed_linear_run_equals_the_in_memory_run() {
    let (reference, rec, streamed) = both("sine-7m", 15.0, 60.0, Solver::Linear);
    assert_eq!(rec.time_s, reference.time_s);
    assert_eq!(rec.channels, reference.channels);
    check_metrics(&reference, &streamed);
}

#[test]
fn a_streamed_nonlinear_run_equals_the_in_memory_run() {
    let (reference, rec, streamed) = both("apg-bumps", 20.0, 15.0, nonlinear());
    assert_eq!(rec.time_s, reference.time_s);
    assert_eq!(rec.channels, reference.channels);
    check_metrics(&reference, &streamed);
}

/// A sink that checks what the march promises: rows in order, on the
/// planned grid `t_k = k Δt`, blocks of at most 128, every sample once.
struct Checker {
    next: usize,
    n: usize,
    dt: f64,
    channels: usize,
}

impl ChannelSink for Checker {
    fn start(&mut self, plan: &RunPlan<'_>) -> ControlFlow<()> {
        self.n = plan.n_samples;
        self.dt = plan.dt_s;
        self.channels = plan.channels.len();
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        assert_eq!(rows.first(), self.next);
        assert!(!rows.is_empty() && rows.len() <= 128);
        for (j, &t) in rows.time_s().iter().enumerate() {
            assert_eq!(t.to_bits(), ((self.next + j) as f64 * self.dt).to_bits());
        }
        for c in 0..self.channels {
            assert_eq!(rows.column(c).len(), rows.len());
        }
        self.next += rows.len();
        ControlFlow::Continue(())
    }
}

#[test]
fn the_march_pushes_every_row_once_in_order_on_the_planned_grid() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("apg-bumps").unwrap();
    let speed = 20.0 / 3.6;
    for solver in [Solver::Linear, nonlinear()] {
        let sim = Simulator::new(&vehicle, &model, 2e-3, solver, Some(&["accel_seat"])).unwrap();
        let road = RoadInput::new(&vehicle, &course, speed);
        let plan = sim.plan(&road, speed, 3.001).unwrap();
        let mut c = Checker {
            next: 0,
            n: 0,
            dt: 0.0,
            channels: 0,
        };
        let report = sim
            .run_to(&road, speed, 3.001, &mut c, &mut |_| {})
            .unwrap();
        assert_eq!(c.next, c.n);
        assert_eq!(c.n, plan.n_samples);
        assert_eq!(report.samples, plan.n_samples);
        assert_eq!(c.channels, 1);
    }
}

/// A sink that stops the run after `after` rows.
struct StopAfter(usize, usize);

impl ChannelSink for StopAfter {
    fn start(&mut self, _: &RunPlan<'_>) -> ControlFlow<()> {
        ControlFlow::Continue(())
    }

    fn push(&mut self, rows: &Rows<'_>) -> ControlFlow<()> {
        self.1 += rows.len();
        if self.1 >= self.0 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }
}

#[test]
fn a_sink_can_stop_the_run() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    let course = Course::builtin("sine-7m").unwrap();
    let speed = 15.0 / 3.6;
    for solver in [Solver::Linear, nonlinear()] {
        let sim = Simulator::new(&vehicle, &model, 1e-3, solver, None).unwrap();
        let road = RoadInput::new(&vehicle, &course, speed);
        let mut s = StopAfter(300, 0);
        let e = sim
            .run_to(&road, speed, 5.0, &mut s, &mut |_| {})
            .unwrap_err();
        assert!(matches!(e, SimError::Stopped { .. }), "{e:?}");
        // No row is pushed after the stop.
        assert!(s.1 < 300 + 128, "{}", s.1);
    }
}

#[test]
fn the_accumulators_fed_in_pieces_equal_the_whole_signal_functions() {
    let n = 10_007;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * 1e-3;
            3.0 + (2.0 * t).sin() + 0.3 * (37.0 * t).cos() + 1e-3 * ((i * 7919) % 13) as f64
        })
        .collect();
    let cfg = WelchConfig::default();
    for piece in [1, 7, 128, 1000, n] {
        let mut s = StatsAccumulator::new();
        let mut w = WelchAccumulator::new(n, 1000.0, &cfg).unwrap();
        for c in x.chunks(piece) {
            s.extend(c);
            w.extend(c);
        }
        assert_eq!(s.finish().unwrap(), dsp::stats(&x).unwrap(), "{piece}");
        assert_eq!(
            w.finish().unwrap(),
            dsp::psd(&x, 1000.0, &cfg).unwrap(),
            "{piece}"
        );
    }
    // Other segmentations: no overlap, 75 %, an explicit length that
    // leaves samples after the last segment.
    for cfg in [
        WelchConfig {
            overlap: 0.0,
            ..WelchConfig::default()
        },
        WelchConfig {
            overlap: 0.75,
            segment_len: Some(1000),
            ..WelchConfig::default()
        },
    ] {
        let mut w = WelchAccumulator::new(n, 1000.0, &cfg).unwrap();
        for c in x.chunks(333) {
            w.extend(c);
        }
        assert_eq!(w.finish().unwrap(), dsp::psd(&x, 1000.0, &cfg).unwrap());
    }
}

#[test]
fn the_accumulators_refuse_what_the_whole_signal_functions_refuse() {
    let cfg = WelchConfig::default();
    let mut x = vec![1.0; 100];
    x[42] = f64::NAN;
    let mut s = StatsAccumulator::new();
    s.extend(&x);
    assert_eq!(s.finish().unwrap_err(), dsp::stats(&x).unwrap_err());
    let mut w = WelchAccumulator::new(100, 10.0, &cfg).unwrap();
    w.extend(&x);
    assert_eq!(
        w.finish().unwrap_err(),
        dsp::psd(&x, 10.0, &cfg).unwrap_err()
    );
    assert!(StatsAccumulator::new().finish().is_err());
    assert!(WelchAccumulator::new(10, 10.0, &cfg).is_err());
    // Too few or too many samples for the length it was made for.
    let mut w = WelchAccumulator::new(100, 10.0, &cfg).unwrap();
    w.extend(&[0.5; 99]);
    assert!(matches!(
        w.finish(),
        Err(dsp::DspError::LengthMismatch { a: 100, b: 99 })
    ));
    let mut w = WelchAccumulator::new(100, 10.0, &cfg).unwrap();
    w.extend(&[0.5; 101]);
    assert!(w.finish().is_err());
}

#[test]
fn the_window_of_a_plan_is_the_window_of_its_response() {
    let vehicle = Vehicle::bmp2();
    let model = Model::from_vehicle(&vehicle);
    for (course, duration) in [("sine-7m", 60.0), ("sine-7m", 1.0), ("apg-bumps", 200.0)] {
        let course = Course::builtin(course).unwrap();
        let speed = 15.0 / 3.6;
        let sim = Simulator::new(
            &vehicle,
            &model,
            1e-3,
            Solver::Linear,
            Some(&["accel_seat"]),
        )
        .unwrap();
        let road = RoadInput::new(&vehicle, &course, speed);
        let plan = sim.plan(&road, speed, duration).unwrap();
        let r = sim.run(&road, speed, duration, &mut |_| {}).unwrap();
        let w = Window::for_plan(&plan);
        assert_eq!(w, Window::default_for(&r));
        assert_eq!(w.plan_indices(&plan), w.indices(&r.time_s));
    }
}

//! Section 8: road loads — Eq. 10 as printed and corrected, the simulated
//! forces into the hull, per-station peaks, the strain calibration.

use anyhow::Result;
use trackride::loads::StrainCalibration;
use trackride::paper;

use super::title;
use crate::render::Source;
use crate::render::plots::{HLine, Series, XyPlot, decimate_minmax};
use crate::report::html::{Cell, Figure, Page, Table};
use trackride::study::differences::{SineEq10, strain_station};
use trackride::study::{RunKind, Study, TrackKey, TrackStudy};

pub fn write(page: &mut Page, s: &Study) -> Result<()> {
    page.section("loads", title("loads"));
    let eq10 = SineEq10::of(s)?;
    page.p(&format!(
        "The paper estimates the dynamic force into the hull in closed form (Eq. 10): F_T = sqrt(Σ k_i² Y² + ω² Σ c_i² Y²), ω = 2π v / λ, \
         summed over all {} stations with the linear wheel rates. As printed, its damping term carries Y instead of Y². \
         The simulation gives the force directly: the sum of the suspension forces into the hull.",
        s.vehicle.stations.len()
    ));
    super::warn_speed(page, s);
    let mut eq = eq10_table(s, &eq10);
    super::note_speed(&mut eq, s);
    page.table(eq);
    page.table(hull_force_table(s, eq10.eq10.corrected_n()));
    page.table(station_peak_table(s));
    let cal = StrainCalibration::new(paper::STRAIN_CALIBRATION.0, paper::STRAIN_CALIBRATION.1)?;
    page.table(strain_table(s, &cal));
    let mut figs = Vec::new();
    if let Some(fig) = station4_plot(s)? {
        figs.push(fig);
    }
    figs.push(hull_force_plot(s, eq10.eq10.corrected_n())?);
    page.figures(figs, 2);
    Ok(())
}

/// Eq. 10 as printed and corrected, beside the paper's value.
fn eq10_table(s: &Study, eq10: &SineEq10) -> Table {
    let SineEq10 {
        eq10: e,
        amplitude_m: amp,
        wavelength_m: lambda,
    } = eq10;
    let (amp, lambda) = (*amp, *lambda);
    let mut t = Table::new(
        "eq10",
        "Eq. 10 road-load estimate: as printed and corrected vs the paper",
        &["quantity", "trackride", "paper", "difference", "unit"],
    )
    .with_sources(&[
        None,
        Some(Source::Linear),
        Some(Source::PaperSimulated),
        None,
        None,
    ]);
    let mut row = |q: &str, a: Option<f64>, d: usize, b: Option<f64>, u: &str| {
        t.row(vec![
            Cell::text(q),
            Cell::opt(a, d),
            Cell::opt(b, d),
            Cell::diff(a, b),
            Cell::text(u),
        ]);
    };
    row(
        "amplitude Y",
        Some(amp),
        3,
        Some(paper::SINE_AMPLITUDE_M),
        "m",
    );
    row(
        "wavelength λ",
        Some(lambda),
        2,
        Some(paper::SINE_WAVELENGTH_M),
        "m",
    );
    row(
        "speed v",
        Some(s.speed_mps),
        4,
        Some(paper::TEST_SPEED_KMH / 3.6),
        "m/s",
    );
    row(
        "ω = 2π v / λ",
        Some(e.omega_rad_per_s),
        4,
        Some(paper::EQ10_OMEGA_RAD_PER_S),
        "rad/s",
    );
    row("Σ k_i²", Some(e.sum_k2), 0, None, "(N/m)²");
    row("Σ c_i²", Some(e.sum_c2), 0, None, "(N·s/m)²");
    row(
        "F_T corrected (Y²)",
        Some(e.corrected_n()),
        2,
        Some(paper::EQ10_PRINTED_N),
        "N",
    );
    row(
        "F_T as printed (Y)",
        Some(e.as_printed_n()),
        2,
        Some(paper::EQ10_PRINTED_N),
        "N",
    );
    t
}

/// The simulated total suspension force into the hull, every run.
fn hull_force_table(s: &Study, eq10_corrected_n: f64) -> Table {
    let mut t = Table::new(
        "hull_force",
        "Simulated total suspension force into the hull (sum over all stations, compression positive)",
        &[
            "track",
            "run",
            "static [N]",
            "max [N]",
            "min [N]",
            "dynamic part: peak |F| [N]",
            "dynamic part: RMS [N]",
            "dynamic part: p-p [N]",
        ],
    );
    for tr in &s.tracks {
        for r in &tr.runs {
            let stat = r.response.channel("hull_force_total").map(|c| c.data[0]);
            let tot = r.m("hull_force_total").map(|m| m.stats);
            let dy = r.m("hull_force_dyn").map(|m| m.stats);
            t.row(vec![
                Cell::text(&tr.course.name),
                Cell::text(Source::from(r.kind).label()),
                Cell::opt(stat, 0),
                Cell::opt(tot.as_ref().map(|x| x.max), 0),
                Cell::opt(tot.as_ref().map(|x| x.min), 0),
                Cell::opt(dy.as_ref().map(|x| x.max_abs), 0),
                Cell::opt(dy.as_ref().map(|x| x.rms), 0),
                Cell::opt(dy.as_ref().map(|x| x.peak_to_peak), 0),
            ]);
        }
    }
    t.note(format!(
        "Compare the dynamic peak with Eq. 10: corrected {:.0} N, paper {:.0} N.",
        eq10_corrected_n,
        paper::EQ10_PRINTED_N
    ));
    t
}

/// Peak suspension force per station, every track and solver.
fn station_peak_table(s: &Study) -> Table {
    let mut header = vec!["station".to_string(), "static [N]".to_string()];
    let mut sources = vec![None, Some(Source::Linear)];
    for tr in &s.tracks {
        for kind in [RunKind::Linear, RunKind::Nonlinear] {
            let src = Source::from(kind);
            header.push(format!(
                "{} {} max [N]",
                tr.course.name,
                if src == Source::Linear {
                    "linear"
                } else {
                    "nonlinear"
                }
            ));
            sources.push(Some(src));
        }
    }
    for tr in &s.tracks {
        header.push(format!("{} nonlinear min [N]", tr.course.name));
        sources.push(Some(Source::Nonlinear));
    }
    let hdr: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(
        "station_peak_forces",
        "Peak suspension force per station (static preload included, compression positive)",
        &hdr,
    )
    .with_sources(&sources);
    for st in &s.vehicle.stations {
        let ch = format!("susp_force_{}", st.name);
        let stat = s
            .track(TrackKey::Sine)
            .run(RunKind::Linear)
            .response
            .channel(&ch)
            .map(|c| c.data[0]);
        let mut row = vec![Cell::text(&st.name), Cell::opt(stat, 0)];
        for tr in &s.tracks {
            for kind in [RunKind::Linear, RunKind::Nonlinear] {
                row.push(Cell::opt(tr.run(kind).max(&ch), 0));
            }
        }
        for tr in &s.tracks {
            row.push(Cell::opt(
                tr.run(RunKind::Nonlinear).m(&ch).map(|m| m.stats.min),
                0,
            ));
        }
        t.row(row);
    }
    t
}

/// The strain-gauge calibration at station 4 and the simulated peak through it.
fn strain_table(s: &Study, cal: &StrainCalibration) -> Table {
    let (peak_ue, paper_peak_n) = paper::STRAIN_EXAMPLE;
    let st4 = strain_station(s.vehicle);
    let sine = s.track(TrackKey::Sine);
    let mut t = Table::new(
        "strain_calibration",
        "Strain-gauge calibration at wheel station 4 (Tables 5–6) and the sinusoidal-track peak",
        &["quantity", "value", "paper", "unit"],
    )
    .with_sources(&[
        None,
        Some(Source::Linear),
        Some(Source::PaperExperimental),
        None,
    ]);
    t.row(vec![
        Cell::text("calibration load (station 4, weighbridge)"),
        Cell::Num(cal.load_n, 0),
        Cell::Num(paper::STRAIN_CALIBRATION.0, 0),
        Cell::text("N"),
    ]);
    t.row(vec![
        Cell::text("calibration strain"),
        Cell::Num(cal.strain_ue, 2),
        Cell::Num(paper::STRAIN_CALIBRATION.1, 2),
        Cell::text("µm/m"),
    ]);
    t.row(vec![
        Cell::text("calibration factor"),
        Cell::Num(cal.n_per_ue(), 3),
        Cell::Blank,
        Cell::text("N per µm/m"),
    ]);
    t.row(vec![
        Cell::text(format!("peak strain {peak_ue} µm/m → load")),
        Cell::Num(cal.load_for(peak_ue), 2),
        Cell::Num(paper_peak_n, 2),
        Cell::text("N"),
    ]);
    if let Some(n4) = &st4 {
        let ch = format!("susp_force_{n4}");
        for kind in [RunKind::Linear, RunKind::Nonlinear] {
            let src = Source::from(kind);
            let mx = sine.run(kind).max(&ch);
            t.row(vec![
                Cell::text(format!(
                    "simulated peak suspension force at {n4}, sine, {}",
                    src.label()
                )),
                Cell::opt(mx, 0),
                Cell::Num(paper_peak_n, 0),
                Cell::text("N"),
            ]);
            t.row(vec![
                Cell::text(format!(
                    "  as strain through the same calibration, {}",
                    src.label()
                )),
                Cell::opt(mx.map(|f| f / cal.n_per_ue()), 1),
                Cell::Num(peak_ue, 1),
                Cell::text("µm/m"),
            ]);
        }
    }
    t.note("The paper reads the peak strain of one station (station 4) as the force \"transmitted to the hull\" and finds it close to Eq. 10, which sums all 12 stations: two different quantities.");
    t
}

/// Station 4's suspension force over time beside the paper's calibrated peak
/// (none when the vehicle has no station 4).
fn station4_plot(s: &Study) -> Result<Option<Figure>> {
    let (peak_ue, paper_peak_n) = paper::STRAIN_EXAMPLE;
    let sine = s.track(TrackKey::Sine);
    let Some(n4) = strain_station(s.vehicle) else {
        return Ok(None);
    };
    let mut p = XyPlot::new(
        "plot-loads-station4",
        &format!("Suspension force at station 4 ({n4}), {}", sine.course.name),
        "time [s]",
        "suspension force [kN]",
    );
    push_both_solvers_kn(&mut p, sine, &format!("susp_force_{n4}"));
    p.hlines.push(HLine {
        label: format!(
            "paper experimental: {peak_ue} µm/m peak → {:.0} N",
            paper_peak_n
        ),
        color: Source::PaperExperimental.color(),
        y: paper_peak_n / 1e3,
        dashed: true,
    });
    Ok(Some(Figure {
        svg: p.render()?,
        caption: "Station 4 suspension force with its static preload, beside the load the paper calibrates from its peak strain.".into(),
    }))
}

/// Adds channel `ch` (N) of the linear and the nonlinear run of `track` to
/// `p` in kN, min/max-decimated, the linear one drawn thicker.
fn push_both_solvers_kn(p: &mut XyPlot, track: &TrackStudy, ch: &str) {
    for kind in [RunKind::Linear, RunKind::Nonlinear] {
        let src = Source::from(kind);
        let r = track.run(kind);
        if let Some(c) = r.response.channel(ch) {
            let kn: Vec<f64> = c.data.iter().map(|x| x / 1e3).collect();
            p.series.push(
                Series::of(src, decimate_minmax(&r.response.time_s, &kn, 1400))
                    .width(if src == Source::Linear { 2 } else { 1 }),
            );
        }
    }
}

/// The dynamic force into the hull over time beside Eq. 10's amplitude.
fn hull_force_plot(s: &Study, eq10_corrected_n: f64) -> Result<Figure> {
    let sine = s.track(TrackKey::Sine);
    let mut p = XyPlot::new(
        "plot-loads-hull",
        &format!("Dynamic force into the hull, {}", sine.course.name),
        "time [s]",
        "dynamic hull force [kN]",
    );
    push_both_solvers_kn(&mut p, sine, "hull_force_dyn");
    for (sign, label) in [
        (1.0, "paper Eq. 10 printed: ±26,647.52 N".to_string()),
        (-1.0, String::new()),
    ] {
        p.hlines.push(HLine {
            label,
            color: Source::PaperSimulated.color(),
            y: sign * paper::EQ10_PRINTED_N / 1e3,
            dashed: true,
        });
    }
    for (sign, label) in [
        (1.0, format!("Eq. 10 corrected: ±{:.0} N", eq10_corrected_n)),
        (-1.0, String::new()),
    ] {
        p.hlines.push(HLine {
            label,
            color: Source::Linear.color(),
            y: sign * eq10_corrected_n / 1e3,
            dashed: true,
        });
    }
    Ok(Figure {
        svg: p.render()?,
        caption: "Dynamic part of the total suspension force into the hull, beside Eq. 10's amplitude (as printed by the paper and corrected).".into(),
    })
}

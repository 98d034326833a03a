//! The report's headline answers: the box at the top of report.html and
//! the `headline` block of summary.json, made from one struct so the two
//! cannot disagree. Each answer links to the section that shows its evidence.

use std::fmt::Write as _;

use anyhow::Result;
use serde::Serialize;
use trackride::mobility::LimitSpeed;
use trackride::paper::{self, Location};
use trackride::study::comfort::ComfortEvaluation;
use trackride::study::differences::SineEq10;
use trackride::study::ride_limit::RideLimitCurve;
use trackride::study::{RunKind, Study, TrackKey, location_channel, match_table4};
use trackride::units::mps_to_kmh;

use crate::render::{escape, grouped};

/// ISO 8608 classes whose ride-limiting speed is a headline.
const RIDE_LIMIT_CLASSES: [char; 2] = ['D', 'F'];

/// A hull or seat mode against its Table 4 row.
#[derive(Serialize)]
pub struct ModeHeadline {
    /// `hull bounce`, `hull pitch`, `hull roll`, `seat bounce`.
    pub mode: String,
    /// trackride's undamped natural frequency, Hz.
    pub trackride_hz: Option<f64>,
    /// Table 4, Hz.
    pub paper_hz: f64,
    /// `100 (trackride − paper) / paper`, %.
    pub difference_pct: Option<f64>,
}

/// The wheel-hop band: the frequencies of the modes matched to Table 4's
/// wheel rows, lowest and highest, Hz.
#[derive(Serialize)]
pub struct WheelHopHeadline {
    pub trackride_hz: Option<[f64; 2]>,
    pub paper_hz: [f64; 2],
}

/// RMS acceleration at the hull CG or the seat on one track.
#[derive(Serialize)]
pub struct RmsHeadline {
    /// `sine` or `apg`.
    pub track: &'static str,
    /// `hull CG` or `driver seat`.
    pub location: &'static str,
    /// trackride linear and nonlinear, m/s².
    pub linear_m_per_s2: Option<f64>,
    pub nonlinear_m_per_s2: Option<f64>,
    /// The paper's experimental and simulated RMS as printed (labelled g,
    /// magnitudes of m/s²).
    pub paper_experimental_printed: f64,
    pub paper_simulated_printed: f64,
    /// The paper's table number (7 or 9).
    pub table: u8,
}

/// The dynamic road load into the hull on the sine against Eq. 10.
#[derive(Serialize)]
pub struct RoadLoadHeadline {
    /// The paper's Eq. 10 result, N.
    pub paper_eq10_n: f64,
    /// Eq. 10 with this vehicle, corrected (Y²) and as printed (Y), N.
    pub eq10_corrected_n: f64,
    pub eq10_as_printed_n: f64,
    /// Simulated peak |dynamic force| into the hull, linear and nonlinear, N.
    pub simulated_linear_peak_n: Option<f64>,
    pub simulated_nonlinear_peak_n: Option<f64>,
}

/// ISO 2631-1 at the seat on one track (linear run).
#[derive(Serialize)]
pub struct ComfortHeadline {
    pub track: &'static str,
    /// Frequency-weighted RMS (Wk), m/s².
    pub a_w_m_per_s2: f64,
    /// Annex C comfort reaction.
    pub comfort_class: String,
    /// Absorbed power, W.
    pub absorbed_power_w: f64,
}

/// The ride-limiting speed on one ISO 8608 class.
#[derive(Serialize)]
pub struct RideLimitHeadline {
    /// `D`, `F`.
    pub class: char,
    /// `found`, `above_range` (the limit lies above `bound_kmh`),
    /// `below_range` (below it).
    pub status: &'static str,
    /// The limit speed when found, km/h; `null` otherwise.
    pub speed_kmh: Option<f64>,
    /// The edge of the search range when not found, km/h; `null` when found.
    pub bound_kmh: Option<f64>,
    /// Absorbed-power limit, W.
    pub limit_w: f64,
}

/// Every headline answer (summary.json's `headline`).
#[derive(Serialize)]
pub struct Headline {
    /// The study's speed and the paper's, km/h.
    pub speed_kmh: f64,
    pub paper_speed_kmh: f64,
    pub modes: Vec<ModeHeadline>,
    pub wheel_hop: WheelHopHeadline,
    pub rms: Vec<RmsHeadline>,
    pub road_load: RoadLoadHeadline,
    pub comfort: Vec<ComfortHeadline>,
    pub ride_limit: Vec<RideLimitHeadline>,
}

impl Headline {
    /// The answers of a computed study.
    ///
    /// # Errors
    /// When Eq. 10 cannot be evaluated for the vehicle.
    pub fn of(s: &Study, comfort: &[ComfortEvaluation], curve: &RideLimitCurve) -> Result<Self> {
        let matches = match_table4(&s.model, &s.undamped, &s.damped);
        let mut modes = Vec::new();
        let mut hop: Option<[f64; 2]> = None;
        let mut paper_hop = [f64::INFINITY, 0.0f64];
        for m in &matches {
            let f = m.undamped.map(|i| s.undamped[i].frequency_hz);
            if m.dof.is_wheel() {
                paper_hop = [paper_hop[0].min(m.paper_hz), paper_hop[1].max(m.paper_hz)];
                if let Some(f) = f {
                    hop = Some(hop.map_or([f, f], |[a, b]| [a.min(f), b.max(f)]));
                }
                continue;
            }
            modes.push(ModeHeadline {
                mode: m.dof.motion_name(&s.model.station_names),
                trackride_hz: f,
                paper_hz: m.paper_hz,
                difference_pct: f.map(|f| 100.0 * (f - m.paper_hz) / m.paper_hz),
            });
        }
        let mut rms = Vec::new();
        for key in TrackKey::ALL {
            let t = s.track(key);
            let (table, rows) = key.acceleration_table();
            for (loc, name) in [
                (Location::HullCg, "hull CG"),
                (Location::DriverSeat, "driver seat"),
            ] {
                let Some(row) = rows.iter().find(|r| r.location == loc) else {
                    continue;
                };
                let ch = location_channel(s.vehicle, loc);
                let get = |k: RunKind| ch.as_deref().and_then(|c| t.run(k).rms(c));
                rms.push(RmsHeadline {
                    track: key.id(),
                    location: name,
                    linear_m_per_s2: get(RunKind::Linear),
                    nonlinear_m_per_s2: get(RunKind::Nonlinear),
                    paper_experimental_printed: row.experimental_rms,
                    paper_simulated_printed: row.simulated_rms,
                    table,
                });
            }
        }
        let eq10 = SineEq10::of(s)?;
        let sine = s.track(TrackKey::Sine);
        let peak = |k: RunKind| sine.run(k).m("hull_force_dyn").map(|m| m.stats.max_abs);
        let road_load = RoadLoadHeadline {
            paper_eq10_n: paper::EQ10_PRINTED_N,
            eq10_corrected_n: eq10.eq10.corrected_n(),
            eq10_as_printed_n: eq10.eq10.as_printed_n(),
            simulated_linear_peak_n: peak(RunKind::Linear),
            simulated_nonlinear_peak_n: peak(RunKind::Nonlinear),
        };
        let comfort = comfort
            .iter()
            .filter(|e| e.channel == "accel_seat" && e.run == RunKind::Linear)
            .map(|e| ComfortHeadline {
                track: e.track.id(),
                a_w_m_per_s2: e.metrics.a_w,
                comfort_class: e.metrics.comfort.label(),
                absorbed_power_w: e.absorbed_power_w,
            })
            .collect();
        let ride_limit = RIDE_LIMIT_CLASSES
            .iter()
            .filter_map(|&c| curve.levels.iter().find(|l| l.level.class == Some(c)))
            .map(|l| {
                let (status, speed, bound) = match &l.outcome {
                    LimitSpeed::Found { speed_mps, .. } => {
                        ("found", Some(mps_to_kmh(*speed_mps)), None)
                    }
                    LimitSpeed::BeyondRange { speed_mps, .. } => {
                        ("above_range", None, Some(mps_to_kmh(*speed_mps)))
                    }
                    LimitSpeed::BelowRange { speed_mps, .. } => {
                        ("below_range", None, Some(mps_to_kmh(*speed_mps)))
                    }
                };
                RideLimitHeadline {
                    class: l.level.class.unwrap_or('?'),
                    status,
                    speed_kmh: speed,
                    bound_kmh: bound,
                    limit_w: curve.settings.limit_w,
                }
            })
            .collect();
        Ok(Self {
            speed_kmh: s.speed_kmh,
            paper_speed_kmh: paper::TEST_SPEED_KMH,
            modes,
            wheel_hop: WheelHopHeadline {
                trackride_hz: hop,
                paper_hz: paper_hop,
            },
            rms,
            road_load,
            comfort,
            ride_limit,
        })
    }

    /// Whether the study ran at another speed than the paper's trials.
    pub fn speed_differs(&self) -> bool {
        (self.speed_kmh - self.paper_speed_kmh).abs() > 1e-9
    }

    /// The summary box at the top of the page.
    pub fn to_html(&self) -> String {
        let mut h = String::from(
            "<section id=\"summary\" class=\"summary\">\n<h2>Summary: the headline answers</h2>\n",
        );
        if self.speed_differs() {
            let _ = writeln!(
                h,
                "<p class=\"warn\"><b>Speed differs from the paper:</b> this report runs at {} km/h; \
                 the paper's Tables 7–12 and Eq. 10 are from its {} km/h trials, so the comparisons below are not like for like.</p>",
                grouped(self.speed_kmh, 1),
                grouped(self.paper_speed_kmh, 1)
            );
        }
        h.push_str("<div class=\"cards\">\n");
        h.push_str(&self.modes_card());
        h.push_str(&self.rms_card());
        h.push_str(&self.load_card());
        h.push_str(&self.comfort_card());
        h.push_str(&self.ride_limit_card());
        h.push_str("</div>\n</section>\n");
        h
    }

    fn modes_card(&self) -> String {
        let mut c = card_head("#modes", "Modes against Table 4", "section 4");
        c.push_str("<table class=\"mini\"><tr><th>mode</th><th>trackride [Hz]</th><th>paper [Hz]</th><th>diff.</th></tr>\n");
        for m in &self.modes {
            let _ = writeln!(
                c,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{:.2}</td><td class=\"num\">{}</td></tr>",
                escape(&m.mode),
                opt(m.trackride_hz, 3),
                m.paper_hz,
                m.difference_pct
                    .map_or("—".into(), |p| format!("{p:+.0} %"))
            );
        }
        let w = &self.wheel_hop;
        let _ = writeln!(
            c,
            "<tr><td>wheel hop</td><td class=\"num\">{}</td><td class=\"num\">{:.1}–{:.1}</td><td></td></tr>",
            w.trackride_hz
                .map_or("—".into(), |[a, b]| format!("{a:.1}–{b:.1}")),
            w.paper_hz[0],
            w.paper_hz[1]
        );
        c.push_str("</table></div>\n");
        c
    }

    fn rms_card(&self) -> String {
        let mut c = card_head(
            "#sine-accelerations",
            "RMS acceleration, hull CG and seat",
            "sections 5, 6",
        );
        c.push_str("<table class=\"mini\"><tr><th>track, location</th><th>linear</th><th>nonlinear</th><th>paper exp.</th><th>paper sim.</th></tr>\n");
        for r in &self.rms {
            let _ = writeln!(
                c,
                "<tr><td><a href=\"#{}-accelerations\">{}</a>, {}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td class=\"num\">{:.2}</td><td class=\"num\">{:.2}</td></tr>",
                r.track,
                if r.track == "sine" { "sine" } else { "APG" },
                r.location,
                opt(r.linear_m_per_s2, 3),
                opt(r.nonlinear_m_per_s2, 3),
                r.paper_experimental_printed,
                r.paper_simulated_printed
            );
        }
        c.push_str("</table><p class=\"note\">trackride in m/s²; the paper's Tables 7 and 9 as printed (labelled g, magnitudes of m/s²).</p></div>\n");
        c
    }

    fn load_card(&self) -> String {
        let l = &self.road_load;
        let mut c = card_head("#loads", "Road load into the hull (sine)", "section 8");
        let _ = writeln!(
            c,
            "<table class=\"mini\">\
             <tr><td>paper, Eq. 10</td><td class=\"num\">{} N</td></tr>\
             <tr><td>Eq. 10 corrected (Y²), this vehicle</td><td class=\"num\">{} N</td></tr>\
             <tr><td>Eq. 10 as printed (Y), this vehicle</td><td class=\"num\">{} N</td></tr>\
             <tr><td>simulated peak |F_dyn|, linear</td><td class=\"num\">{} N</td></tr>\
             <tr><td>simulated peak |F_dyn|, nonlinear</td><td class=\"num\">{} N</td></tr></table></div>",
            grouped(l.paper_eq10_n, 0),
            grouped(l.eq10_corrected_n, 0),
            grouped(l.eq10_as_printed_n, 0),
            opt_grouped(l.simulated_linear_peak_n),
            opt_grouped(l.simulated_nonlinear_peak_n),
        );
        c
    }

    fn comfort_card(&self) -> String {
        let mut c = card_head("#comfort", "Comfort at the seat (ISO 2631-1)", "section 10");
        c.push_str("<table class=\"mini\"><tr><th>track</th><th>a_w [m/s²]</th><th>Annex C reaction</th><th>absorbed power [W]</th></tr>\n");
        for e in &self.comfort {
            let _ = writeln!(
                c,
                "<tr><td>{}</td><td class=\"num\">{:.3}</td><td>{}</td><td class=\"num\">{:.2}</td></tr>",
                if e.track == "sine" { "sine" } else { "APG" },
                e.a_w_m_per_s2,
                escape(&e.comfort_class),
                e.absorbed_power_w
            );
        }
        c.push_str(
            "</table><p class=\"note\">Linear model, metrics window of the tables.</p></div>\n",
        );
        c
    }

    fn ride_limit_card(&self) -> String {
        let mut c = card_head(
            "#ride-limit",
            "Ride-limiting speed (absorbed power)",
            "section 10",
        );
        c.push_str(
            "<table class=\"mini\"><tr><th>ISO 8608 class</th><th>speed at the limit</th></tr>\n",
        );
        for r in &self.ride_limit {
            let v = match (r.status, r.speed_kmh, r.bound_kmh) {
                ("found", Some(v), _) => format!("{v:.1} km/h at {} W", r.limit_w),
                ("above_range", _, Some(b)) => format!("above {b:.0} km/h (not reached)"),
                (_, _, Some(b)) => format!("below {b:.1} km/h"),
                _ => "—".into(),
            };
            let _ = writeln!(c, "<tr><td>{}</td><td>{}</td></tr>", r.class, v);
        }
        c.push_str("</table></div>\n");
        c
    }
}

fn card_head(href: &str, title: &str, where_: &str) -> String {
    format!(
        "<div class=\"card\"><h3><a href=\"{href}\">{}</a> <span class=\"where\">{}</span></h3>\n",
        escape(title),
        escape(where_)
    )
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("—".into(), |v| format!("{v:.decimals$}"))
}

fn opt_grouped(v: Option<f64>) -> String {
    v.map_or("—".into(), |v| grouped(v, 0))
}

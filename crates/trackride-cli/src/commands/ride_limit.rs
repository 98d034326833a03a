//! `trackride ride-limit`: the ride-limiting speed curve — for each
//! roughness level (ISO 8608 class or RMS height) the speed at which the
//! absorbed power at the driver's seat reaches a limit, and optionally the
//! speed at which a half-round obstacle gives a peak seat acceleration limit.
//! SI in the engine; km/h, mm and g only here.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use serde::Serialize;
use trackride::mobility::obstacle::{self, ObstacleResult, ObstacleSettings};
use trackride::mobility::ride_limit::{self, LevelResult, RideLimitError, RideLimitSettings};
use trackride::mobility::{LimitSpeed, Progress, RoughnessLevel, SearchSettings};
use trackride::modal::StepLimit;
use trackride::sim::{Solver, Tolerances};
use trackride::terrain::LeftRight;
use trackride::units::{STANDARD_GRAVITY_M_PER_S2, kmh_to_mps, mps_to_kmh};
use trackride::{Model, Vehicle};

use super::{UsageError, print_json};
use crate::simulation::SolverArg;
use crate::table::{Align, Table};

/// ISO 8608 class letters parsed from `A-H`, `C,D,E`, `CDE` or `d`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Classes(pub Vec<char>);

/// Parse `--classes`: a range `X-Y`, or letters separated by commas or
/// nothing; each A–H, either case.
fn parse_classes(s: &str) -> Result<Classes, String> {
    let letter = |c: char| -> Result<char, String> {
        let u = c.to_ascii_uppercase();
        if ('A'..='H').contains(&u) {
            Ok(u)
        } else {
            Err(format!(
                "`{c}` is not an ISO 8608 class: use letters A to H, a range such as A-H or a list such as C,D,E"
            ))
        }
    };
    let t: String = s.chars().filter(|c| !c.is_whitespace()).collect();
    let mut out = Vec::new();
    if let Some((a, b)) = t.split_once('-') {
        let (mut ca, mut cb) = (a.chars(), b.chars());
        let (Some(x), None, Some(y), None) = (ca.next(), ca.next(), cb.next(), cb.next()) else {
            return Err(format!(
                "`{s}`: a range is two class letters joined by `-`, e.g. A-H"
            ));
        };
        let (x, y) = (letter(x)?, letter(y)?);
        if x > y {
            return Err(format!("`{s}`: the range runs backwards (write {y}-{x})"));
        }
        out.extend(x..=y);
    } else {
        for c in t.chars().filter(|&c| c != ',') {
            let c = letter(c)?;
            if !out.contains(&c) {
                out.push(c);
            }
        }
    }
    if out.is_empty() {
        return Err("no class given: use letters A to H, e.g. A-H or C,D".into());
    }
    Ok(Classes(out))
}

/// RMS roughness values, mm.
#[derive(Clone, Debug, PartialEq)]
pub struct RmsList(pub Vec<f64>);

/// Parse `--rms-mm`: positive numbers separated by commas.
fn parse_rms(s: &str) -> Result<RmsList, String> {
    let mut out = Vec::new();
    for part in s.split(',') {
        let p = part.trim();
        let v: f64 = p
            .parse()
            .map_err(|_| format!("`{p}` is not a number of millimetres"))?;
        if !(v.is_finite() && v > 0.0) {
            return Err(format!(
                "`{p}`: an RMS roughness must be a positive number of millimetres"
            ));
        }
        out.push(v);
    }
    Ok(RmsList(out))
}

#[derive(Args, Debug)]
pub struct RideLimitArgs {
    /// ISO 8608 classes: a range (A-H), a list (C,D,E) or one letter.
    /// Default A-H.
    #[arg(long, value_name = "A-H", value_parser = parse_classes, conflicts_with = "rms_mm")]
    pub classes: Option<Classes>,
    /// RMS road heights instead of classes, mm, comma-separated (converted
    /// to G_d(n0) on the generator's band).
    #[arg(long, value_name = "LIST", value_parser = parse_rms, allow_hyphen_values = true)]
    pub rms_mm: Option<RmsList>,
    /// Absorbed-power limit at the seat, W.
    #[arg(long, value_name = "W", default_value_t = trackride::comfort::DEFAULT_LIMIT_W, value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub limit_w: f64,
    /// Also find the speed at which a half-round obstacle of this height
    /// (chord twice the height, under both tracks) reaches the peak seat
    /// acceleration limit, m.
    #[arg(long, value_name = "H", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub obstacle_m: Option<f64>,
    /// Peak seat acceleration limit over the obstacle, g.
    #[arg(long, value_name = "G", default_value_t = 2.5, value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub obstacle_limit_g: f64,
    /// Solver (nonlinear: asymmetric dampers, lift-off and bump stops).
    #[arg(long, value_enum, default_value_t = SolverArg::Linear)]
    pub solver: SolverArg,
    /// Road length driven at every speed, m.
    #[arg(long, value_name = "M", default_value_t = ride_limit::DEFAULT_LENGTH_M, value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub length_m: f64,
    /// Seed of the random road (the same road at every speed).
    #[arg(long, default_value_t = ride_limit::DEFAULT_SEED)]
    pub seed: u64,
    /// Lowest speed searched, km/h.
    #[arg(long, value_name = "V", default_value_t = 1.0, value_parser = crate::args::speed_kmh, allow_hyphen_values = true)]
    pub min_kmh: f64,
    /// Highest speed searched, km/h.
    #[arg(long, value_name = "V", default_value_t = 100.0, value_parser = crate::args::speed_kmh, allow_hyphen_values = true)]
    pub max_kmh: f64,
    /// Output step of the absorbed-power runs, s (at most 0.01: the
    /// absorbed-power filter needs 100 Hz). Default: 0.01 s, or the largest
    /// of 5, 2, 1, 0.5 ms … that gives the vehicle's highest mode 10 samples
    /// per period. The obstacle runs use 1 ms (or finer, likewise), or --dt-s
    /// when it is finer.
    #[arg(long = "dt-s", alias = "dt", value_name = "S", value_parser = crate::args::positive, allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the curve as an SVG plot.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Overwrite the plot file if it exists.
    #[arg(long, requires = "plot")]
    pub force: bool,
}

impl RideLimitArgs {
    fn solver(&self) -> Solver {
        self.solver.solver(Tolerances::default())
    }

    fn search(&self) -> Result<SearchSettings> {
        if self.length_m > ride_limit::MAX_LENGTH_M {
            usage_bail!(
                "--length-m {}: at most {} m of road per simulation",
                self.length_m,
                ride_limit::MAX_LENGTH_M
            );
        }
        if self.min_kmh >= self.max_kmh {
            return Err(UsageError(format!(
                "--min-kmh {} must be below --max-kmh {}",
                self.min_kmh, self.max_kmh
            ))
            .into());
        }
        Ok(SearchSettings {
            min_speed_mps: kmh_to_mps(self.min_kmh),
            max_speed_mps: kmh_to_mps(self.max_kmh),
            ..SearchSettings::default()
        })
    }
}

/// The engine's checks of the settings and of the size of the study
/// ([`RideLimitSettings::check`], [`ObstacleSettings::check`],
/// [`ride_limit::check_work`]) before any run, with messages naming the
/// options as typed and in their units.
fn check_before_runs(
    v: &Vehicle,
    model: &Model,
    limit: &StepLimit,
    a: &RideLimitArgs,
    levels: usize,
    settings: &RideLimitSettings,
    obstacle: Option<&ObstacleSettings>,
) -> Result<()> {
    let option = |name: &str, value: f64| -> String {
        match name {
            "limit_w" => format!("--limit-w {}", a.limit_w),
            "length_m" => format!("--length-m {}", a.length_m),
            "height_m" => format!("--obstacle-m {}", a.obstacle_m.unwrap_or(value)),
            "limit_mps2" => format!("--obstacle-limit-g {}", a.obstacle_limit_g),
            "dt_s" => format!("--dt-s {value}"),
            other => format!("{other} = {value}"),
        }
    };
    let bad = |e: RideLimitError| -> anyhow::Error {
        match e {
            RideLimitError::BadSetting {
                name,
                value,
                reason,
            } => UsageError(format!("{}: {reason}", option(name, value))).into(),
            other => other.into(),
        }
    };
    settings.check().map_err(bad)?;
    if let Some(o) = obstacle {
        o.check().map_err(bad)?;
    }
    let Err(e) = ride_limit::check_work(v, model, levels, settings, obstacle) else {
        return Ok(());
    };
    let step = crate::simulation::step_words(
        settings.dt_s,
        a.dt.is_some(),
        ride_limit::DEFAULT_DT_S,
        limit,
    );
    let levels_remedy = match e {
        RideLimitError::TooMuchWork { .. } => ", fewer levels (--classes, --rms-mm)",
        _ => "",
    };
    let dt_remedy = if a.dt.is_some() && settings.dt_s < ride_limit::DEFAULT_DT_S {
        ", or a coarser --dt-s"
    } else if settings.dt_s < ride_limit::DEFAULT_DT_S {
        " (the step is as coarse as the vehicle's highest mode allows)"
    } else {
        ""
    };
    let remedy = format!("a shorter --length-m, a higher --min-kmh{levels_remedy}{dt_remedy}");
    match crate::simulation::ride_limit_budget_message(&e, &step, &remedy) {
        Some(m) => Err(UsageError(format!(
            "--length-m {} from --min-kmh {}: {m}",
            a.length_m, a.min_kmh
        ))
        .into()),
        None => Err(e.into()),
    }
}

pub fn run(v: &Vehicle, a: &RideLimitArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        super::plot::check_target(p, a.force)?;
    }
    let search = a.search()?;
    let solver = a.solver();
    let model = Model::from_vehicle(v);
    let limit = StepLimit::of(&model)?;
    let dt_s = match a.dt {
        Some(dt) => {
            trackride::study::check_step(dt, &limit).map_err(crate::args::dt_error)?;
            dt
        }
        None => limit.step(ride_limit::DEFAULT_DT_S),
    };
    let settings = RideLimitSettings {
        road: trackride::terrain::Iso8608 {
            seed: a.seed,
            ..ride_limit::default_road()
        },
        length_m: a.length_m,
        limit_w: a.limit_w,
        dt_s,
        solver,
        search,
        ..RideLimitSettings::default()
    };
    let levels: Vec<RoughnessLevel> = match (&a.rms_mm, &a.classes) {
        (Some(RmsList(list)), _) => list
            .iter()
            .map(|mm| {
                RoughnessLevel::rms(mm * 1e-3, &settings.road).map_err(|e| match e {
                    RideLimitError::BadSetting { reason, .. } => {
                        anyhow::Error::from(UsageError(format!("--rms-mm {mm}: {reason}")))
                    }
                    other => other.into(),
                })
            })
            .collect::<Result<_>>()?,
        (None, classes) => {
            let default = Classes(('A'..='H').collect());
            classes
                .as_ref()
                .unwrap_or(&default)
                .0
                .iter()
                .map(|&c| RoughnessLevel::class(c, &settings.road))
                .collect::<Result<_, _>>()?
        }
    };
    let obstacle = a.obstacle_m.map(|h| ObstacleSettings {
        limit_mps2: a.obstacle_limit_g * STANDARD_GRAVITY_M_PER_S2,
        dt_s: limit.step(obstacle::DEFAULT_DT_S).min(dt_s),
        solver,
        // The obstacle's peak is far from monotone in speed: its dense scan.
        search: SearchSettings {
            scan_points: obstacle::DEFAULT_SCAN_POINTS,
            ..search
        },
        ..ObstacleSettings::new(h)
    });
    check_before_runs(
        v,
        &model,
        &limit,
        a,
        levels.len(),
        &settings,
        obstacle.as_ref(),
    )?;
    let bar = progress_bar(levels.len() + usize::from(obstacle.is_some()));
    // Piped, a nonlinear search (tens of seconds a level) still says what it
    // is doing: one plain line on stderr per finished search.
    let lines = bar.is_none() && matches!(settings.solver, Solver::Nonlinear { .. });
    let started = std::time::Instant::now();
    let reported = std::sync::atomic::AtomicUsize::new(0);
    let progress = |p: Progress| {
        if let Some(b) = &bar {
            b.set_position(p.searches_done as u64);
            b.set_message(format!("{} simulations", p.simulations));
        } else if lines
            && p.searches_done
                > reported.fetch_max(p.searches_done, std::sync::atomic::Ordering::Relaxed)
        {
            eprintln!("{}", progress_line(&p, started.elapsed().as_secs_f64()));
        }
    };
    let study =
        trackride::mobility::study(v, &model, &levels, &settings, obstacle.as_ref(), &progress);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let study = study?;
    if let Some(p) = &a.plot {
        let svg = crate::render::ride_limit::plot_svg(
            v,
            &settings,
            &study.levels,
            study.obstacle.as_ref(),
        )?;
        super::plot::write_plot(p, &svg)?;
    }
    if a.json {
        return print_json(&study_json(
            v,
            &settings,
            &study.levels,
            study.obstacle.as_ref(),
        ));
    }
    print_table(v, &settings, &study.levels, study.obstacle.as_ref());
    if let Some(p) = &a.plot {
        outln!("\nwrote {}", p.display());
    }
    Ok(())
}

/// `ride limit: 3/8 searches done, 41 simulations, 12.3 s elapsed, about
/// 20 s left` (the time left extrapolated from the searches done so far).
fn progress_line(p: &Progress, elapsed_s: f64) -> String {
    let left = if p.searches_done > 0 && p.searches_done < p.searches_total {
        let left_s =
            elapsed_s / p.searches_done as f64 * (p.searches_total - p.searches_done) as f64;
        format!(", about {left_s:.0} s left")
    } else {
        String::new()
    };
    format!(
        "ride limit: {}/{} searches done, {} simulations, {elapsed_s:.1} s elapsed{left}",
        p.searches_done, p.searches_total, p.simulations
    )
}

/// A bar over the searches on stderr when it is a terminal, with the time
/// elapsed and an estimate of the time left.
fn progress_bar(total: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::stderr().is_terminal() {
        return None;
    }
    let b = indicatif::ProgressBar::new(total as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} ride limit: {pos}/{len} searches [{bar:30}] {msg}, {elapsed} elapsed, ETA {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    b.enable_steady_tick(std::time::Duration::from_millis(200));
    Some(b)
}

fn solver_name(s: Solver) -> &'static str {
    match s {
        Solver::Linear => "linear",
        Solver::Nonlinear {
            method: trackride::sim::NonlinearMethod::Dopri5,
            ..
        } => "nonlinear (Dormand–Prince 5(4))",
        Solver::Nonlinear { .. } => "nonlinear",
    }
}

fn left_right_label(lr: &LeftRight) -> String {
    match lr {
        LeftRight::Independent => "independent tracks".into(),
        LeftRight::Identical => "identical tracks".into(),
        LeftRight::Coherent { coherence_length_m } => {
            format!("coherent tracks (L_c = {coherence_length_m} m)")
        }
    }
}

/// The speed, bracket, value and note cells of one outcome, for tables.
fn outcome_cells(o: &LimitSpeed, unit: &str, decimals: usize) -> [String; 4] {
    match o {
        LimitSpeed::Found {
            speed_mps,
            bracket_mps,
            value,
            ..
        } => [
            format!("{:.2}", mps_to_kmh(*speed_mps)),
            format!(
                "{:.3}–{:.3}",
                mps_to_kmh(bracket_mps[0]),
                mps_to_kmh(bracket_mps[1])
            ),
            format!("{value:.decimals$}"),
            String::new(),
        ],
        LimitSpeed::BelowRange {
            speed_mps, value, ..
        } => [
            format!("< {:.1}", mps_to_kmh(*speed_mps)),
            "—".into(),
            "—".into(),
            format!(
                "below the range: already {value:.decimals$} {unit} at {:.1} km/h",
                mps_to_kmh(*speed_mps)
            ),
        ],
        LimitSpeed::BeyondRange {
            speed_mps, value, ..
        } => [
            format!("> {:.1}", mps_to_kmh(*speed_mps)),
            "—".into(),
            "—".into(),
            format!(
                "beyond the range: only {value:.decimals$} {unit} at {:.1} km/h",
                mps_to_kmh(*speed_mps)
            ),
        ],
    }
}

fn print_table(
    v: &Vehicle,
    s: &RideLimitSettings,
    levels: &[LevelResult],
    obstacle: Option<&ObstacleResult>,
) {
    let r = &s.road;
    outln!(
        "Ride-limiting speed of {} ({} solver): absorbed power at the seat (TACOM) reaches {} W",
        v.name,
        solver_name(s.solver),
        s.limit_w
    );
    outln!(
        "road: ISO 8608, waviness {}, band {}–{} cycle/m, seed {}, {}; {} m at every speed after {} m flat, dt = {} s",
        r.waviness,
        r.band_cycles_per_m[0],
        r.band_cycles_per_m[1],
        r.seed,
        left_right_label(&r.left_right),
        s.length_m,
        s.run_in_m,
        s.dt_s
    );
    outln!(
        "search {:.1}–{:.1} km/h: {} log-spaced scan points, then Illinois to {:.2} km/h\n",
        mps_to_kmh(s.search.min_speed_mps),
        mps_to_kmh(s.search.max_speed_mps),
        s.search.scan_points,
        mps_to_kmh(s.search.tolerance_mps)
    );
    let mut t = Table::new(
        &[
            "level",
            "G_d(n0) m³",
            "RMS mm",
            "limit km/h",
            "bracket km/h",
            "P at limit W",
            "evaluations",
            "",
        ],
        &[
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Left,
        ],
    );
    for l in levels {
        let [speed, bracket, value, note] = outcome_cells(&l.outcome, "W", 3);
        let evals = l.outcome.evaluations().to_string();
        t.row(vec![
            l.level.label(),
            format!("{:.3e}", l.level.gd_n0_m3),
            format!("{:.1}", 1e3 * l.level.rms_m),
            speed,
            bracket,
            value,
            evals,
            note,
        ]);
    }
    out!("{}", t.render());
    if let Some(o) = obstacle {
        let g = o.limit_mps2 / STANDARD_GRAVITY_M_PER_S2;
        let [speed, bracket, value, note] = outcome_cells(&o.outcome, "m/s²", 2);
        let evals = o.outcome.evaluations();
        outln!(
            "\nhalf-round obstacle {} m (chord {} m, track enveloping over {} m), peak seat acceleration limit {g} g = {:.2} m/s²:",
            o.height_m,
            2.0 * o.height_m,
            o.envelope_m,
            o.limit_mps2
        );
        if note.is_empty() {
            outln!(
                "  limit {speed} km/h (bracket {bracket} km/h), peak {value} m/s² at it, {evals} evaluations"
            );
        } else {
            outln!("  {note}");
        }
    }
}

/// A limit-speed outcome in km/h. Every outcome has the same fields, so a
/// table of them has one schema: `status` says which it is, `speed_kmh`
/// and `bracket_kmh` are null when the limit lies outside the search range,
/// and `value` is the criterion at `value_at_kmh` (the limit speed, or the
/// end of the range that was searched).
#[derive(Serialize)]
struct OutcomeJson {
    status: &'static str,
    speed_kmh: Option<f64>,
    bracket_kmh: Option<[f64; 2]>,
    value: f64,
    value_at_kmh: f64,
}

/// An outcome with the number of runs it took.
#[derive(Serialize)]
struct SearchJson {
    #[serde(flatten)]
    outcome: OutcomeJson,
    evaluations: usize,
}

impl SearchJson {
    fn of(o: &LimitSpeed) -> Self {
        let outcome = match *o {
            LimitSpeed::Found {
                speed_mps,
                bracket_mps,
                value,
                ..
            } => OutcomeJson {
                status: "found",
                speed_kmh: Some(mps_to_kmh(speed_mps)),
                bracket_kmh: Some(bracket_mps.map(mps_to_kmh)),
                value,
                value_at_kmh: mps_to_kmh(speed_mps),
            },
            LimitSpeed::BelowRange {
                speed_mps, value, ..
            } => OutcomeJson {
                status: "below_range",
                speed_kmh: None,
                bracket_kmh: None,
                value,
                value_at_kmh: mps_to_kmh(speed_mps),
            },
            LimitSpeed::BeyondRange {
                speed_mps, value, ..
            } => OutcomeJson {
                status: "beyond_range",
                speed_kmh: None,
                bracket_kmh: None,
                value,
                value_at_kmh: mps_to_kmh(speed_mps),
            },
        };
        Self {
            outcome,
            evaluations: o.evaluations(),
        }
    }
}

/// A roughness level and its limit speed.
#[derive(Serialize)]
struct LevelJson {
    #[serde(flatten)]
    search: SearchJson,
    class: Option<String>,
    gd_n0_m3: f64,
    rms_mm: f64,
}

/// The half-round obstacle and its limit speed.
#[derive(Serialize)]
struct ObstacleJson {
    #[serde(flatten)]
    search: SearchJson,
    height_m: f64,
    shape: &'static str,
    envelope_m: f64,
    measure: &'static str,
    limit_mps2: f64,
    limit_g: f64,
}

/// The ISO 8608 road of the study.
#[derive(Serialize)]
struct RoadJson {
    standard: &'static str,
    waviness: f64,
    band_cycles_per_m: [f64; 2],
    seed: u64,
    tracks: String,
    spacing_m: f64,
    taper_m: f64,
}

/// The speed search, km/h.
#[derive(Serialize)]
struct SpeedSearchJson {
    min_kmh: f64,
    max_kmh: f64,
    scan_points: usize,
    tolerance_kmh: f64,
}

/// `trackride ride-limit --json` (keys print in alphabetical order, see [`print_json`]).
#[derive(Serialize)]
struct StudyJson<'a> {
    vehicle: &'a str,
    solver: &'static str,
    measure: &'static str,
    limit_w: f64,
    road: RoadJson,
    length_m: f64,
    run_in_m: f64,
    dt_s: f64,
    search: SpeedSearchJson,
    levels: Vec<LevelJson>,
    obstacle: Option<ObstacleJson>,
}

fn study_json<'a>(
    v: &'a Vehicle,
    s: &RideLimitSettings,
    levels: &[LevelResult],
    obstacle: Option<&ObstacleResult>,
) -> StudyJson<'a> {
    let r = &s.road;
    StudyJson {
        vehicle: &v.name,
        solver: solver_name(s.solver),
        measure: "absorbed power at the seat (TACOM), W",
        limit_w: s.limit_w,
        road: RoadJson {
            standard: "ISO 8608",
            waviness: r.waviness,
            band_cycles_per_m: r.band_cycles_per_m,
            seed: r.seed,
            tracks: left_right_label(&r.left_right),
            spacing_m: r.spacing_m,
            taper_m: r.taper_m,
        },
        length_m: s.length_m,
        run_in_m: s.run_in_m,
        dt_s: s.dt_s,
        search: SpeedSearchJson {
            min_kmh: mps_to_kmh(s.search.min_speed_mps),
            max_kmh: mps_to_kmh(s.search.max_speed_mps),
            scan_points: s.search.scan_points,
            tolerance_kmh: mps_to_kmh(s.search.tolerance_mps),
        },
        levels: levels
            .iter()
            .map(|l| LevelJson {
                search: SearchJson::of(&l.outcome),
                class: l.level.class.map(String::from),
                gd_n0_m3: l.level.gd_n0_m3,
                rms_mm: 1e3 * l.level.rms_m,
            })
            .collect(),
        obstacle: obstacle.map(|o| ObstacleJson {
            search: SearchJson::of(&o.outcome),
            height_m: o.height_m,
            shape: "half-round, chord twice the height, both tracks",
            envelope_m: o.envelope_m,
            measure: "peak |seat acceleration|, m/s²",
            limit_mps2: o.limit_mps2,
            limit_g: o.limit_mps2 / STANDARD_GRAVITY_M_PER_S2,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_lines_extrapolate_the_time_left() {
        let p = |done, sims| Progress {
            searches_done: done,
            searches_total: 8,
            simulations: sims,
        };
        assert_eq!(
            progress_line(&p(2, 30), 10.0),
            "ride limit: 2/8 searches done, 30 simulations, 10.0 s elapsed, about 30 s left"
        );
        assert_eq!(
            progress_line(&p(8, 90), 40.0),
            "ride limit: 8/8 searches done, 90 simulations, 40.0 s elapsed"
        );
    }

    #[test]
    fn classes_parse() {
        assert_eq!(parse_classes("A-H").unwrap().0.len(), 8);
        assert_eq!(parse_classes("c-e").unwrap().0, vec!['C', 'D', 'E']);
        assert_eq!(parse_classes("C,D, f").unwrap().0, vec!['C', 'D', 'F']);
        assert_eq!(parse_classes("DD").unwrap().0, vec!['D']);
        for bad in ["Z", "A-Z", "H-A", "AB-C", "", ",", "A-"] {
            assert!(parse_classes(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn rms_parse() {
        assert_eq!(parse_rms("5, 10,20").unwrap().0, vec![5.0, 10.0, 20.0]);
        for bad in ["-5", "0", "x", "5,,6", "inf", "NaN"] {
            assert!(parse_rms(bad).is_err(), "{bad}");
        }
    }
}

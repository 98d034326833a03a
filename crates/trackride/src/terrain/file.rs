//! Course files (TOML) → validated [`Course`].

use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use super::profile::MAX_SLOPE;
use super::{
    Bump, BumpList, BumpShape, BumpSide, Course, CourseKind, Iso8608, LeftRight, RandomBumps, Sine,
    Surface, Tabulated, iso8608,
};
use crate::input::{FileCtx, InputError, Num, table_only};

table_only!(RawSine, RawBump, RawRandomBumps, RawIso, RawProfile);

/// Longest course, m.
const MAX_LENGTH_M: f64 = 1e6;
/// Shortest course, m (less than a road-wheel spacing is no course).
const MIN_LENGTH_M: f64 = 1.0;
/// Lowest bump height |h|, m (below a millimetre is surface texture).
const MIN_BUMP_HEIGHT_M: f64 = 1e-3;
/// Shortest track-enveloping contact length, m (a few centimetres of pad).
const MIN_ENVELOPE_M: f64 = 0.05;
/// Most grid points of an enveloped course (about 0.6 GB while enveloping).
const MAX_ENVELOPE_POINTS: f64 = 1e7;
/// Lowest ISO 8608 `G_d(n₀)`, m³ (1/16000 of class A's: RMS well below a millimetre).
const MIN_GD_N0_M3: f64 = 1e-9;
/// Largest RMS height of an ISO 8608 road over its band, m (the bumps' ±2 m).
const MAX_ISO_RMS_M: f64 = 2.0;
/// Shortest coherence length of the two tracks, m.
const MIN_COHERENCE_LENGTH_M: f64 = 0.01;

/// Most grid points of a generated ISO 8608 profile per track (2²⁴: 128 MiB
/// per track; 840 km at the default 0.05 m spacing).
const MAX_ISO8608_POINTS: f64 = 16_777_216.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCourse {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    #[serde(default)]
    length_m: Option<Num>,
    #[serde(default)]
    run_in_m: Option<Num>,
    #[serde(default)]
    envelope_length_m: Option<Num>,
    #[serde(default)]
    sine: Option<Spanned<RawSine>>,
    #[serde(default)]
    bumps: Option<Spanned<Vec<Spanned<RawBump>>>>,
    #[serde(default)]
    random_bumps: Option<Spanned<RawRandomBumps>>,
    #[serde(default)]
    iso8608: Option<Spanned<RawIso>>,
    #[serde(default)]
    profile: Option<Spanned<RawProfile>>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawSine {
    wavelength_m: Num,
    amplitude_m: Num,
    #[serde(default)]
    right_phase_deg: Option<Num>,
    #[serde(default)]
    fade_m: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawBump {
    shape: Spanned<String>,
    height_m: Num,
    length_m: Num,
    position_m: Num,
    #[serde(default)]
    side: Option<Spanned<String>>,
    #[serde(default)]
    top_length_m: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawRandomBumps {
    seed: Spanned<u64>,
    count: Spanned<u64>,
    heights_m: Spanned<Vec<f64>>,
    length_range_m: Spanned<Vec<f64>>,
    spacing_range_m: Spanned<Vec<f64>>,
    shapes: Spanned<Vec<String>>,
    #[serde(default)]
    single_side_probability: Option<Num>,
    #[serde(default)]
    start_m: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawIso {
    #[serde(default)]
    class: Option<Spanned<String>>,
    #[serde(default)]
    gd_n0_m3: Option<Num>,
    #[serde(default)]
    waviness: Option<Num>,
    #[serde(default)]
    band_cycles_per_m: Option<Spanned<Vec<f64>>>,
    seed: Spanned<u64>,
    #[serde(default)]
    left_right: Option<Spanned<String>>,
    #[serde(default)]
    coherence_length_m: Option<Num>,
    #[serde(default)]
    spacing_m: Option<Num>,
    #[serde(default)]
    taper_m: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawProfile {
    file: Spanned<String>,
}

pub(super) fn parse(text: &str, file: &str, dir: Option<&Path>) -> Result<Course, InputError> {
    let ctx = FileCtx::new(file, text);
    let raw: RawCourse = ctx.parse_toml()?;
    let name = raw.name.get_ref().trim().to_string();
    if name.is_empty() {
        return Err(ctx.err("name", raw.name.span(), "must not be empty"));
    }
    let given: Vec<&str> = [
        ("sine", raw.sine.is_some()),
        ("bumps", raw.bumps.is_some()),
        ("random_bumps", raw.random_bumps.is_some()),
        ("iso8608", raw.iso8608.is_some()),
        ("profile", raw.profile.is_some()),
    ]
    .iter()
    .filter(|(_, g)| *g)
    .map(|(n, _)| *n)
    .collect();
    if given.len() != 1 {
        return Err(ctx.err(
            "(document)",
            0..0,
            format!(
                "a course needs exactly one of [sine], [[bumps]], [random_bumps], [iso8608], [profile]; found {}",
                if given.is_empty() { "none".to_string() } else { given.join(", ") }
            ),
        ));
    }
    let run_in_m = match &raw.run_in_m {
        Some(n) => ctx.within("run_in_m", n, 0.0, 1e4, "m")?.value,
        None => 20.0,
    };
    let (kind, surface, length_m) = if let Some(s) = &raw.sine {
        sine_surface(&ctx, &raw, s)?
    } else if let Some(list) = &raw.bumps {
        bumps_surface(&ctx, &raw, list)?
    } else if let Some(rb) = &raw.random_bumps {
        random_bumps_surface(&ctx, &raw, rb)?
    } else if let Some(iso) = &raw.iso8608 {
        iso_surface(&ctx, &raw, iso)?
    } else {
        let p = raw.profile.as_ref().expect("checked above");
        profile_surface(&ctx, &raw, p, dir)?
    };
    let course = Course {
        name,
        description: raw.description.clone(),
        kind,
        length_m,
        run_in_m,
        envelope_length_m: None,
        surface,
    };
    enveloped(&ctx, &raw, course)
}

/// `length_m` within [`MIN_LENGTH_M`, `MAX_LENGTH_M`]; an error naming it
/// when `required` and missing.
fn length_m(ctx: &FileCtx, raw: &RawCourse, required: bool) -> Result<Option<f64>, InputError> {
    match &raw.length_m {
        Some(n) => Ok(Some(
            ctx.within("length_m", n, MIN_LENGTH_M, MAX_LENGTH_M, "m")?
                .value,
        )),
        None if required => Err(ctx.err(
            "length_m",
            raw.name.span(),
            "missing field `length_m` (required for this course type)",
        )),
        None => Ok(None),
    }
}

/// `[sine]`: whole wavelengths of `length_m`, slope at most [`MAX_SLOPE`].
fn sine_surface(
    ctx: &FileCtx,
    raw: &RawCourse,
    s: &Spanned<RawSine>,
) -> Result<(CourseKind, Surface, f64), InputError> {
    let r = s.get_ref();
    let wavelength_m = ctx
        .within("sine.wavelength_m", &r.wavelength_m, 0.05, 1e4, "m")?
        .value;
    let amplitude_m = ctx
        .within("sine.amplitude_m", &r.amplitude_m, 0.0, 5.0, "m")?
        .value;
    let slope = std::f64::consts::TAU * amplitude_m / wavelength_m;
    if slope > MAX_SLOPE {
        return Err(ctx.err(
            "sine.amplitude_m",
            r.amplitude_m.span(),
            format!(
                "the sine's steepest slope 2π A / λ = {slope:.3} is steeper than {MAX_SLOPE} (79°): \
                 lower the amplitude or lengthen the wavelength"
            ),
        ));
    }
    let right_phase_rad = match &r.right_phase_deg {
        Some(p) => {
            ctx.angle_deg("sine.right_phase_deg", p, -360.0, 360.0)?
                .value
        }
        None => 0.0,
    };
    let nominal = length_m(ctx, raw, true)?.expect("required");
    let waves = (nominal / wavelength_m).floor();
    if waves < 1.0 {
        return Err(ctx.err(
            "length_m",
            raw.length_m.as_ref().expect("given").span(),
            "shorter than one wavelength",
        ));
    }
    let length_m = waves * wavelength_m;
    let fade_m = match &r.fade_m {
        Some(f) => {
            ctx.within("sine.fade_m", f, 0.0, 0.5 * length_m, "m")?
                .value
        }
        None => 0.0,
    };
    let sine = Sine {
        wavelength_m,
        amplitude_m,
        right_phase_rad,
        fade_m,
        length_m,
    };
    Ok((CourseKind::Sine, Surface::Sine(sine), length_m))
}

/// `[[bumps]]`: the listed bumps, within `length_m` when given.
fn bumps_surface(
    ctx: &FileCtx,
    raw: &RawCourse,
    list: &Spanned<Vec<Spanned<RawBump>>>,
) -> Result<(CourseKind, Surface, f64), InputError> {
    let mut out = Vec::with_capacity(list.get_ref().len());
    for (i, b) in list.get_ref().iter().enumerate() {
        out.push(bump(ctx, &format!("bumps[{i}]"), b.get_ref())?);
    }
    if out.is_empty() {
        return Err(ctx.err("bumps", list.span(), "no bump listed"));
    }
    let end = out
        .iter()
        .map(|b| b.position_m + b.length_m)
        .fold(0.0, f64::max);
    let length_m = length_m(ctx, raw, false)?.unwrap_or(end);
    if end > length_m {
        return Err(ctx.err(
            "length_m",
            raw.length_m.as_ref().expect("given").span(),
            format!("a bump ends at {end} m, beyond the course length"),
        ));
    }
    Ok((
        CourseKind::Bumps,
        Surface::Bumps(BumpList::new(out)),
        length_m,
    ))
}

/// `[random_bumps]`: the generated bumps, within `length_m`.
fn random_bumps_surface(
    ctx: &FileCtx,
    raw: &RawCourse,
    rb: &Spanned<RawRandomBumps>,
) -> Result<(CourseKind, Surface, f64), InputError> {
    let gen_ = random_bumps(ctx, rb)?;
    let list = gen_.generate();
    let end = list
        .iter()
        .map(|b| b.position_m + b.length_m)
        .fold(0.0, f64::max);
    let length_m = length_m(ctx, raw, true)?.expect("required");
    if end > length_m {
        return Err(ctx.err(
            "random_bumps.count",
            rb.get_ref().count.span(),
            format!("the {} bumps end at {end:.1} m, beyond length_m = {length_m} m: lower the count or the spacing", list.len()),
        ));
    }
    Ok((
        CourseKind::RandomBumps(gen_),
        Surface::Bumps(BumpList::new(list)),
        length_m,
    ))
}

/// `[iso8608]`: the random road generated on its grid (at most
/// [`MAX_ISO8608_POINTS`] points).
fn iso_surface(
    ctx: &FileCtx,
    raw: &RawCourse,
    iso: &Spanned<RawIso>,
) -> Result<(CourseKind, Surface, f64), InputError> {
    let spec = iso_spec(ctx, iso)?;
    let length_m = length_m(ctx, raw, true)?.expect("required");
    // Bounded work: the profile is generated on a grid before any run.
    let points = length_m / spec.spacing_m;
    if points > MAX_ISO8608_POINTS {
        return Err(ctx.err(
            "length_m",
            raw.length_m.as_ref().expect("given").span(),
            format!(
                "{length_m} m at iso8608.spacing_m = {} m is {points:.0} grid points, above the limit of {MAX_ISO8608_POINTS}: shorten the course or coarsen the spacing",
                spec.spacing_m
            ),
        ));
    }
    let t = spec.generate(length_m);
    let l = t.length_m();
    Ok((CourseKind::Iso8608(spec), Surface::Tabulated(t), l))
}

/// `[profile]`: a measured profile read from a CSV file (relative to `dir`),
/// which sets its own length.
fn profile_surface(
    ctx: &FileCtx,
    raw: &RawCourse,
    p: &Spanned<RawProfile>,
    dir: Option<&Path>,
) -> Result<(CourseKind, Surface, f64), InputError> {
    let rel = p.get_ref().file.get_ref();
    let path = match dir {
        Some(d) => d.join(rel),
        None => Path::new(rel).to_path_buf(),
    };
    let t = Tabulated::from_csv_file(&path).map_err(|e| match e {
        InputError::Io { message, .. } => ctx.err(
            "profile.file",
            p.get_ref().file.span(),
            format!("cannot read {}: {message}", path.display()),
        ),
        other => other,
    })?;
    if length_m(ctx, raw, false)?.is_some() {
        return Err(ctx.err(
            "length_m",
            raw.length_m.as_ref().expect("given").span(),
            "a measured profile sets its own length; remove length_m",
        ));
    }
    let l = t.length_m();
    Ok((
        CourseKind::Measured(path.display().to_string()),
        Surface::Tabulated(t),
        l,
    ))
}

/// `envelope_length_m`: the course seen through a tyre/track envelope of
/// that length (at most [`MAX_ENVELOPE_POINTS`] grid points).
fn enveloped(ctx: &FileCtx, raw: &RawCourse, course: Course) -> Result<Course, InputError> {
    match &raw.envelope_length_m {
        Some(n) => {
            let lc = ctx
                .within("envelope_length_m", n, MIN_ENVELOPE_M, 5.0, "m")?
                .value;
            // The grid of Course::enveloped: min(L_c / 20, 1 cm).
            let points = (course.length_m + 2.0 * lc) / (lc / 20.0).min(0.01);
            if points > MAX_ENVELOPE_POINTS {
                return Err(ctx.err(
                    "envelope_length_m",
                    n.span(),
                    format!(
                        "enveloping {} m of course needs {points:.3e} grid points, more than {MAX_ENVELOPE_POINTS:e}: shorten the course",
                        course.length_m
                    ),
                ));
            }
            Ok(course.enveloped(lc))
        }
        None => Ok(course),
    }
}

fn bump(ctx: &FileCtx, path: &str, b: &RawBump) -> Result<Bump, InputError> {
    let shape = shape(
        ctx,
        &format!("{path}.shape"),
        b.shape.get_ref(),
        b.shape.span(),
    )?;
    let height_m = ctx
        .within(&format!("{path}.height_m"), &b.height_m, -2.0, 2.0, "m")?
        .value;
    if height_m.abs() < MIN_BUMP_HEIGHT_M {
        return Err(ctx.err(
            &format!("{path}.height_m"),
            b.height_m.span(),
            format!(
                "{height_m} m is below {MIN_BUMP_HEIGHT_M} m in magnitude: give a bump at least 1 mm high (or deep)"
            ),
        ));
    }
    let length_m = ctx
        .within(&format!("{path}.length_m"), &b.length_m, 0.01, 1000.0, "m")?
        .value;
    let position_m = ctx
        .within(
            &format!("{path}.position_m"),
            &b.position_m,
            0.0,
            MAX_LENGTH_M,
            "m",
        )?
        .value;
    let side = match &b.side {
        None => BumpSide::Both,
        Some(s) => match s.get_ref().as_str() {
            "both" => BumpSide::Both,
            "left" => BumpSide::Left,
            "right" => BumpSide::Right,
            other => {
                return Err(ctx.err(
                    &format!("{path}.side"),
                    s.span(),
                    format!("unknown side `{other}`, expected `both`, `left` or `right`"),
                ));
            }
        },
    };
    let top_length_m = match (&b.top_length_m, shape) {
        (Some(t), BumpShape::Trapezoid) => {
            let v = ctx
                .within(&format!("{path}.top_length_m"), t, 0.0, length_m, "m")?
                .value;
            if v >= length_m {
                return Err(ctx.err(
                    &format!("{path}.top_length_m"),
                    t.span(),
                    "must be shorter than the bump length",
                ));
            }
            v
        }
        (None, BumpShape::Trapezoid) => {
            return Err(ctx.err(
                path,
                b.shape.span(),
                "missing field `top_length_m` (required for a trapezoid)",
            ));
        }
        (Some(t), _) => {
            return Err(ctx.err(
                &format!("{path}.top_length_m"),
                t.span(),
                "only a trapezoid has a top length",
            ));
        }
        (None, _) => 0.0,
    };
    Ok(Bump {
        shape,
        height_m,
        length_m,
        position_m,
        side,
        top_length_m,
    })
}

fn shape(
    ctx: &FileCtx,
    path: &str,
    s: &str,
    span: std::ops::Range<usize>,
) -> Result<BumpShape, InputError> {
    match s {
        "half-sine" => Ok(BumpShape::HalfSine),
        "half-round" => Ok(BumpShape::HalfRound),
        "trapezoid" => Ok(BumpShape::Trapezoid),
        other => Err(ctx.err(
            path,
            span,
            format!("unknown shape `{other}`, expected `half-sine`, `half-round` or `trapezoid`"),
        )),
    }
}

fn range(
    ctx: &FileCtx,
    path: &str,
    v: &Spanned<Vec<f64>>,
    lo: f64,
    hi: f64,
) -> Result<[f64; 2], InputError> {
    let r = v.get_ref();
    if r.len() != 2 || !r.iter().all(|x| x.is_finite()) || r[0] > r[1] || r[0] < lo || r[1] > hi {
        return Err(ctx.err(
            path,
            v.span(),
            format!("must be [min, max] with {lo} ≤ min ≤ max ≤ {hi}"),
        ));
    }
    Ok([r[0], r[1]])
}

fn random_bumps(ctx: &FileCtx, rb: &Spanned<RawRandomBumps>) -> Result<RandomBumps, InputError> {
    let r = rb.get_ref();
    let count = *r.count.get_ref();
    if count == 0 || count > 100_000 {
        return Err(ctx.err(
            "random_bumps.count",
            r.count.span(),
            "must be between 1 and 100000",
        ));
    }
    let heights = r.heights_m.get_ref();
    if heights.is_empty()
        || heights
            .iter()
            .any(|h| !h.is_finite() || h.abs() < MIN_BUMP_HEIGHT_M || h.abs() > 2.0)
    {
        return Err(ctx.err(
            "random_bumps.heights_m",
            r.heights_m.span(),
            format!("must list finite heights of {MIN_BUMP_HEIGHT_M} m to 2 m in magnitude"),
        ));
    }
    let length_range_m = range(
        ctx,
        "random_bumps.length_range_m",
        &r.length_range_m,
        0.01,
        1000.0,
    )?;
    let spacing_range_m = range(
        ctx,
        "random_bumps.spacing_range_m",
        &r.spacing_range_m,
        0.0,
        1e4,
    )?;
    let mut shapes = Vec::new();
    for (i, s) in r.shapes.get_ref().iter().enumerate() {
        shapes.push(shape(
            ctx,
            &format!("random_bumps.shapes[{i}]"),
            s,
            r.shapes.span(),
        )?);
    }
    if shapes.is_empty() {
        return Err(ctx.err(
            "random_bumps.shapes",
            r.shapes.span(),
            "must list at least one shape",
        ));
    }
    let single_side_probability = match &r.single_side_probability {
        Some(p) => {
            ctx.within("random_bumps.single_side_probability", p, 0.0, 1.0, "")?
                .value
        }
        None => 0.0,
    };
    let start_m = match &r.start_m {
        Some(s) => {
            ctx.within("random_bumps.start_m", s, 0.0, MAX_LENGTH_M, "m")?
                .value
        }
        None => 5.0,
    };
    Ok(RandomBumps {
        seed: *r.seed.get_ref(),
        count: count as usize,
        heights_m: heights.clone(),
        length_range_m,
        spacing_range_m,
        shapes,
        single_side_probability,
        start_m,
    })
}

fn iso_spec(ctx: &FileCtx, iso: &Spanned<RawIso>) -> Result<Iso8608, InputError> {
    let r = iso.get_ref();
    let gd_n0_m3 = iso_roughness(ctx, iso)?;
    let waviness = match &r.waviness {
        Some(w) => ctx.within("iso8608.waviness", w, 0.5, 4.0, "")?.value,
        None => 2.0,
    };
    let (band_cycles_per_m, spacing_m) = iso_band_and_spacing(ctx, iso)?;
    let left_right = iso_left_right(ctx, iso)?;
    let taper_m = match &r.taper_m {
        Some(t) => ctx.within("iso8608.taper_m", t, 0.0, 1e3, "m")?.value,
        None => 5.0,
    };
    let spec = Iso8608 {
        gd_n0_m3,
        waviness,
        band_cycles_per_m,
        seed: *r.seed.get_ref(),
        left_right,
        spacing_m,
        taper_m,
    };
    let rms_m = spec.band_variance_m2().sqrt();
    if rms_m.is_nan() || rms_m > MAX_ISO_RMS_M {
        return Err(ctx.err(
            "iso8608",
            iso.span(),
            format!(
                "G_d(n₀), waviness and band give an RMS height of {rms_m:.3e} m over the band, beyond {MAX_ISO_RMS_M} m: \
                 lower gd_n0_m3 or the waviness, or raise the band's lower end"
            ),
        ));
    }
    Ok(spec)
}

/// `class` (A–H) or `gd_n0_m3`, exactly one: G_d(n₀), m³.
fn iso_roughness(ctx: &FileCtx, iso: &Spanned<RawIso>) -> Result<f64, InputError> {
    let r = iso.get_ref();
    Ok(match (&r.class, &r.gd_n0_m3) {
        (Some(c), None) => {
            let s = c.get_ref();
            let mut chars = s.chars();
            match (chars.next(), chars.next()) {
                (Some(ch), None) => iso8608::class_gd_n0_m3(ch),
                _ => None,
            }
            .ok_or_else(|| {
                ctx.err(
                    "iso8608.class",
                    c.span(),
                    format!("unknown class `{s}`, expected one letter A to H"),
                )
            })?
        }
        (None, Some(g)) => {
            ctx.within("iso8608.gd_n0_m3", g, MIN_GD_N0_M3, 1.0, "m³")?
                .value
        }
        (Some(c), Some(_)) => {
            return Err(ctx.err(
                "iso8608.class",
                c.span(),
                "give either class or gd_n0_m3, not both",
            ));
        }
        (None, None) => {
            return Err(ctx.err(
                "iso8608",
                iso.span(),
                "missing roughness: give class = \"A\"…\"H\" or gd_n0_m3",
            ));
        }
    })
}

/// `band_cycles_per_m` (default 0.011–2.83 cycle/m) and `spacing_m`
/// (default 0.05 m), the band below the grid's Nyquist limit.
fn iso_band_and_spacing(
    ctx: &FileCtx,
    iso: &Spanned<RawIso>,
) -> Result<([f64; 2], f64), InputError> {
    let r = iso.get_ref();
    let band_cycles_per_m = match &r.band_cycles_per_m {
        Some(b) => range(ctx, "iso8608.band_cycles_per_m", b, 1e-4, 100.0)?,
        None => [0.011, 2.83],
    };
    if band_cycles_per_m[0] >= band_cycles_per_m[1] {
        let b = r.band_cycles_per_m.as_ref().expect("default band is valid");
        return Err(ctx.err(
            "iso8608.band_cycles_per_m",
            b.span(),
            "min must be below max",
        ));
    }
    let spacing_m = match &r.spacing_m {
        Some(s) => ctx.within("iso8608.spacing_m", s, 1e-3, 1.0, "m")?.value,
        None => 0.05,
    };
    if band_cycles_per_m[1] > 0.5 / spacing_m {
        let b = r
            .band_cycles_per_m
            .as_ref()
            .map_or(iso.span(), |b| b.span());
        return Err(ctx.err(
            "iso8608.band_cycles_per_m",
            b,
            format!("the band reaches {} cycle/m, beyond the grid's Nyquist limit 1/(2·spacing) = {} cycle/m", band_cycles_per_m[1], 0.5 / spacing_m),
        ));
    }
    Ok((band_cycles_per_m, spacing_m))
}

/// `left_right` (independent, identical, or coherent with `coherence_length_m`).
fn iso_left_right(ctx: &FileCtx, iso: &Spanned<RawIso>) -> Result<LeftRight, InputError> {
    let r = iso.get_ref();
    let left_right = match r.left_right.as_ref().map(|s| s.get_ref().as_str()) {
        None | Some("independent") => LeftRight::Independent,
        Some("identical") => LeftRight::Identical,
        Some("coherent") => {
            let Some(l) = &r.coherence_length_m else {
                return Err(ctx.err(
                    "iso8608",
                    iso.span(),
                    "missing field `coherence_length_m` (required by left_right = \"coherent\")",
                ));
            };
            LeftRight::Coherent {
                coherence_length_m: ctx
                    .within(
                        "iso8608.coherence_length_m",
                        l,
                        MIN_COHERENCE_LENGTH_M,
                        1e4,
                        "m",
                    )?
                    .value,
            }
        }
        Some(other) => {
            let s = r.left_right.as_ref().expect("matched Some");
            return Err(ctx.err(
                "iso8608.left_right",
                s.span(),
                format!(
                    "unknown value `{other}`, expected `independent`, `identical` or `coherent`"
                ),
            ));
        }
    };
    if !matches!(left_right, LeftRight::Coherent { .. }) {
        if let Some(l) = &r.coherence_length_m {
            return Err(ctx.err(
                "iso8608.coherence_length_m",
                l.span(),
                "only used with left_right = \"coherent\"",
            ));
        }
    }
    Ok(left_right)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> (String, usize, String) {
        match Course::from_toml_str(text, "c.toml", None) {
            Err(InputError::Invalid {
                path, line, reason, ..
            }) => (path, line, reason),
            other => panic!("expected an error, got {other:?}"),
        }
    }

    #[test]
    fn an_iso8608_grid_too_large_to_generate_is_refused_before_generating() {
        let (p, l, r) = err(
            "name = \"x\"\nlength_m = 1000000\n[iso8608]\nclass = \"D\"\nspacing_m = 0.01\nseed = 1\n",
        );
        assert_eq!((p.as_str(), l), ("length_m", 2));
        assert!(r.contains("grid points"), "{r}");
    }

    #[test]
    fn bad_courses_name_field_and_line() {
        let (p, l, _) = err(
            "name = \"x\"\nlength_m = 100\n[sine]\nwavelength_m = 7\namplitude_m = 0.1\nfoo = 1\n",
        );
        assert_eq!((p.as_str(), l), ("sine.foo", 6));
        let (p, l, _) =
            err("name = \"x\"\nlength_m = -1\n[sine]\nwavelength_m = 7\namplitude_m = 0.1\n");
        assert_eq!((p.as_str(), l), ("length_m", 2));
        let (p, _, r) = err("name = \"x\"\nlength_m = 100\n");
        assert_eq!(p, "(document)");
        assert!(r.contains("exactly one"));
        let (p, l, _) = err(
            "name = \"x\"\n[[bumps]]\nshape = \"cube\"\nheight_m = 0.1\nlength_m = 1\nposition_m = 2\n",
        );
        assert_eq!((p.as_str(), l), ("bumps[0].shape", 3));
        let (p, _, r) = err("name = \"x\"\nlength_m = 100\n[iso8608]\nclass = \"Q\"\nseed = 1\n");
        assert_eq!(p, "iso8608.class");
        assert!(r.contains("A to H"));
        let (p, _, _) = err(
            "name = \"x\"\nlength_m = 50\n[random_bumps]\nseed = 1\ncount = 40\nheights_m = [0.1]\nlength_range_m = [1, 2]\nspacing_range_m = [5, 6]\nshapes = [\"half-sine\"]\n",
        );
        assert_eq!(p, "random_bumps.count");
    }

    #[test]
    fn explicit_bumps_course() {
        let c = Course::from_toml_str(
            "name = \"two\"\n[[bumps]]\nshape = \"trapezoid\"\nheight_m = 0.2\nlength_m = 2\ntop_length_m = 1\nposition_m = 3\nside = \"left\"\n",
            "c.toml",
            None,
        )
        .unwrap();
        assert_eq!(c.length_m, 5.0);
        assert!((c.height(false, 4.0) - 0.2).abs() < 1e-12);
        assert_eq!(c.height(true, 4.0), 0.0);
    }
}

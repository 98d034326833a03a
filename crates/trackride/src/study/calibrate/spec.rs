//! The calibration file: schema and validation into a [`CalibrationSpec`].
//!
//! ```toml
//! vehicle = "bmp2"                 # embedded name, or a vehicle file relative to this file
//! max_iterations = 100             # optional
//! [[parameters]]
//! path = "suspensions.*.spring.wheel_rate_n_per_m"
//! bounds = [30000, 300000]         # every match set to one value; or
//! # scale_bounds = [0.5, 2.0]      # a factor on each match's own value
//! [[targets]]
//! kind = "mode"
//! mode = "hull bounce"             # a motion name (`trackride modal`) or a machine name
//! frequency_hz = 2.38
//! damping_ratio = 0.25             # optional
//! weight = 1.0                     # optional
//! [[targets]]
//! kind = "measured"
//! manifest = "../examples/measured-bmp2-synthetic/manifest.toml"   # or its folder
//! channels = ["hull_cg", "seat"]
//! quantity = "rms"                 # "rms", "psd" (with optional band_hz = [lo, hi]) or "time"
//! ```
//!
//! Refused, with the file, line, column and field: unknown keys, a key of
//! the other kind of target, an unknown mode (the valid names are listed),
//! an unknown channel (listed), a missing manifest, a path that matches no
//! numeric field, bounds that are reversed, empty (`lo = hi`) or exclude the
//! file's value (the initial guess: refused rather than clamped, so the fit
//! always starts from the file), `bounds` on a path whose matches hold
//! different values (all would start at the first one's: use
//! `scale_bounds`), bounds at which the vehicle is not valid, and
//! non-positive targets or weights.

use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::input::{self, FileCtx, FileKind, InputError, table_only};
use crate::measured::{self, MANIFEST_FILE};
use crate::model::{Dof, Model};
use crate::study::design::parameters::{self, Domain, Parameter};
use crate::study::design::source::{self, VehicleSource};

use super::targets::{
    DEFAULT_BAND_HZ, MeasuredQuantity, MeasuredTarget, ModeTarget, Target, channel_names,
};

table_only!(RawParameter, RawTarget);

/// Most iterations a file may ask for.
pub const MAX_ITERATIONS: u64 = 10_000;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCalibration {
    vehicle: Spanned<String>,
    #[serde(default)]
    max_iterations: Option<Spanned<u64>>,
    parameters: Spanned<Vec<Spanned<RawParameter>>>,
    targets: Spanned<Vec<Spanned<RawTarget>>>,
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawParameter {
    path: Spanned<String>,
    #[serde(default)]
    bounds: Option<Spanned<Vec<f64>>>,
    #[serde(default)]
    scale_bounds: Option<Spanned<Vec<f64>>>,
}

crate::input::choice! {
    /// `kind` of a target.
    enum RawKind("kind") {
        Mode = "mode",
        Measured = "measured",
    }
}

#[derive(Debug, Deserialize)]
#[serde(remote = "Self", deny_unknown_fields)]
struct RawTarget {
    kind: Spanned<RawKind>,
    #[serde(default)]
    weight: Option<Spanned<f64>>,
    #[serde(default)]
    mode: Option<Spanned<String>>,
    #[serde(default)]
    frequency_hz: Option<Spanned<f64>>,
    #[serde(default)]
    damping_ratio: Option<Spanned<f64>>,
    #[serde(default)]
    manifest: Option<Spanned<String>>,
    #[serde(default)]
    channels: Option<Spanned<Vec<Spanned<String>>>>,
    #[serde(default)]
    quantity: Option<Spanned<MeasuredQuantity>>,
    #[serde(default)]
    band_hz: Option<Spanned<Vec<f64>>>,
}

/// A calibration file, validated.
#[derive(Clone, Debug)]
pub struct CalibrationSpec {
    /// The file as named (for messages and provenance).
    pub file: String,
    /// The vehicle the file names.
    pub vehicle: VehicleSource,
    /// The free parameters (each with `Domain::Range` or `Domain::Scale`).
    pub parameters: Vec<Parameter>,
    /// What to fit.
    pub targets: Vec<Target>,
    /// Most iterations of the solver.
    pub max_iterations: usize,
}

/// Read and validate the calibration file at `path` (a vehicle file or
/// manifest it names is relative to its folder).
///
/// # Errors
/// [`InputError`] naming the file, line, column and field (see the module
/// documentation), or the vehicle file's or manifest's own error.
pub fn load(path: &Path) -> Result<CalibrationSpec, InputError> {
    let text = input::read_text(path, FileKind::Toml)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    parse(&text, &path.display().to_string(), dir)
}

/// [`load`] for text already read, `file` naming it, `base_dir` its folder.
///
/// # Errors
/// As [`load`].
pub fn parse(text: &str, file: &str, base_dir: &Path) -> Result<CalibrationSpec, InputError> {
    let ctx = FileCtx::new(file, text);
    let raw: RawCalibration = ctx.parse_toml()?;
    if let Some(p) = source::resolve(raw.vehicle.get_ref(), base_dir)
        && !p.exists()
    {
        return Err(ctx.err(
            "vehicle",
            raw.vehicle.span(),
            format!(
                "no vehicle file {} (an embedded name is one of {}; a file is relative to this file's folder)",
                p.display(),
                source::EMBEDDED.join(", ")
            ),
        ));
    }
    let vehicle = source::load(raw.vehicle.get_ref(), base_dir)?;
    let max_iterations = match &raw.max_iterations {
        Some(m) if *m.get_ref() == 0 || *m.get_ref() > MAX_ITERATIONS => {
            return Err(ctx.err(
                "max_iterations",
                m.span(),
                format!("must be 1 to {MAX_ITERATIONS}, got {}", m.get_ref()),
            ));
        }
        Some(m) => *m.get_ref() as usize,
        None => 100,
    };
    if raw.parameters.get_ref().is_empty() {
        return Err(ctx.err(
            "parameters",
            raw.parameters.span(),
            "needs at least one parameter",
        ));
    }
    let mut params = Vec::new();
    for (i, p) in raw.parameters.get_ref().iter().enumerate() {
        params.push(parameter(&ctx, &vehicle, i, p)?);
    }
    for (i, p) in params.iter().enumerate() {
        if let Some(j) = params[..i]
            .iter()
            .position(|q| q.fields.iter().any(|f| p.fields.iter().any(|g| g.0 == f.0)))
        {
            let raw_p = &raw.parameters.get_ref()[i];
            return Err(ctx.err(
                &format!("parameters[{i}].path"),
                raw_p.get_ref().path.span(),
                format!("sets a field parameters[{j}] already sets; each field may be free once"),
            ));
        }
    }
    if raw.targets.get_ref().is_empty() {
        return Err(ctx.err("targets", raw.targets.span(), "needs at least one target"));
    }
    let model = Model::from_vehicle(&vehicle.document.vehicle()?);
    let mut targets = Vec::new();
    for (i, t) in raw.targets.get_ref().iter().enumerate() {
        targets.push(target(&ctx, &model, base_dir, i, t.get_ref())?);
    }
    Ok(CalibrationSpec {
        file: file.to_string(),
        vehicle,
        parameters: params,
        targets,
        max_iterations,
    })
}

/// `[lo, hi]` with finite `lo < hi`.
fn pair(ctx: &FileCtx, path: &str, v: &Spanned<Vec<f64>>) -> Result<(f64, f64), InputError> {
    let err = |reason: String| ctx.err(path, v.span(), reason);
    let &[lo, hi] = &v.get_ref()[..] else {
        return Err(err(format!(
            "needs two numbers [low, high], got {}",
            v.get_ref().len()
        )));
    };
    if !(lo.is_finite() && hi.is_finite()) {
        return Err(err(format!("[{lo}, {hi}]: both ends must be finite")));
    }
    if lo > hi {
        return Err(err(format!(
            "[{lo}, {hi}] is reversed: the first end must be the lower"
        )));
    }
    if lo == hi {
        return Err(err(format!(
            "[{lo}, {hi}] leaves nothing to fit: a fixed value belongs in the vehicle file"
        )));
    }
    Ok((lo, hi))
}

/// One `[[parameters]]` entry.
fn parameter(
    ctx: &FileCtx,
    vehicle: &VehicleSource,
    i: usize,
    p: &Spanned<RawParameter>,
) -> Result<Parameter, InputError> {
    let here = |k: &str| format!("parameters[{i}].{k}");
    let raw = p.get_ref();
    let (key, span, domain) = match (&raw.bounds, &raw.scale_bounds) {
        (Some(b), None) => {
            let (lo, hi) = pair(ctx, &here("bounds"), b)?;
            ("bounds", b.span(), Domain::Range { lo, hi })
        }
        (None, Some(b)) => {
            let (lo, hi) = pair(ctx, &here("scale_bounds"), b)?;
            if lo <= 0.0 {
                return Err(ctx.err(
                    &here("scale_bounds"),
                    b.span(),
                    format!("[{lo}, {hi}]: a factor must be positive"),
                ));
            }
            ("scale_bounds", b.span(), Domain::Scale { lo, hi })
        }
        _ => {
            return Err(ctx.err(
                &format!("parameters[{i}]"),
                p.span(),
                "needs exactly one of `bounds = [low, high]` (values) or `scale_bounds = [low, high]` (factors on the file's values)",
            ));
        }
    };
    let path = raw.path.get_ref();
    let param = Parameter::resolve(&vehicle.document, path, domain.clone())
        .map_err(|e| ctx.err(&here("path"), raw.path.span(), e.to_string()))?;
    let (lo, hi) = match domain {
        Domain::Range { lo, hi } | Domain::Scale { lo, hi } => (lo, hi),
        Domain::Values(_) => unreachable!("calibration domains are ranges or scales"),
    };
    if !param.is_scale() {
        let first = param.fields[0].1;
        if let Some((f, v)) = param.fields.iter().find(|(_, v)| *v != first) {
            return Err(ctx.err(
                &here(key),
                span,
                format!(
                    "`{path}` matches fields with different values ({} = {first}, {f} = {v}): `bounds` would start them all at {first}; use `scale_bounds` (a factor on each)",
                    param.fields[0].0
                ),
            ));
        }
    }
    let x0 = param.baseline();
    if x0 < lo || x0 > hi {
        return Err(ctx.err(
            &here(key),
            span,
            format!(
                "[{lo}, {hi}] excludes the file's {} {x0}, the initial guess: widen the bounds or change the vehicle file",
                if param.is_scale() { "factor" } else { "value" }
            ),
        ));
    }
    for end in [lo, hi] {
        let doc = parameters::apply(
            &vehicle.document,
            std::slice::from_ref(&param),
            &[end],
            None,
        )
        .map_err(|e| ctx.err(&here("path"), raw.path.span(), e.to_string()))?;
        if let Err(e) = doc.vehicle() {
            return Err(ctx.err(
                &here(key),
                span,
                format!("at {end} the vehicle is not valid: {e}"),
            ));
        }
    }
    Ok(param)
}

/// A positive number at `path`.
fn positive(ctx: &FileCtx, path: &str, v: &Spanned<f64>) -> Result<f64, InputError> {
    let x = *v.get_ref();
    if !(x.is_finite() && x > 0.0) {
        return Err(ctx.err(
            path,
            v.span(),
            format!("must be a positive number, got {x}"),
        ));
    }
    Ok(x)
}

/// Refuse the keys that belong to the other kind.
fn refuse_foreign(
    ctx: &FileCtx,
    i: usize,
    kind: &str,
    keys: &[(&str, Option<std::ops::Range<usize>>)],
) -> Result<(), InputError> {
    for (k, span) in keys {
        if let Some(span) = span {
            let other = if kind == "mode" { "measured" } else { "mode" };
            return Err(ctx.err(
                &format!("targets[{i}].{k}"),
                span.clone(),
                format!("belongs to a `{other}` target, not a `{kind}` one"),
            ));
        }
    }
    Ok(())
}

/// The motion names of a model, for messages.
fn mode_names(model: &Model) -> String {
    model
        .dofs()
        .map(|d| format!("`{}`", d.motion_name(&model.station_names)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One `[[targets]]` entry.
fn target(
    ctx: &FileCtx,
    model: &Model,
    base_dir: &Path,
    i: usize,
    t: &RawTarget,
) -> Result<Target, InputError> {
    let here = |k: &str| format!("targets[{i}].{k}");
    let weight = match &t.weight {
        Some(w) => positive(ctx, &here("weight"), w)?,
        None => 1.0,
    };
    let missing = |k: &str| {
        ctx.err(
            &format!("targets[{i}]"),
            t.kind.span(),
            format!("a `{}` target needs `{k}`", t.kind.get_ref().as_str()),
        )
    };
    match t.kind.get_ref() {
        RawKind::Mode => {
            refuse_foreign(
                ctx,
                i,
                "mode",
                &[
                    ("manifest", t.manifest.as_ref().map(Spanned::span)),
                    ("channels", t.channels.as_ref().map(Spanned::span)),
                    ("quantity", t.quantity.as_ref().map(Spanned::span)),
                    ("band_hz", t.band_hz.as_ref().map(Spanned::span)),
                ],
            )?;
            let mode = t.mode.as_ref().ok_or_else(|| missing("mode"))?;
            let dof = Dof::parse(mode.get_ref(), &model.station_names).ok_or_else(|| {
                ctx.err(
                    &here("mode"),
                    mode.span(),
                    format!(
                        "unknown mode `{}`; the modes are named after their motion: {}",
                        mode.get_ref(),
                        mode_names(model)
                    ),
                )
            })?;
            let f = t
                .frequency_hz
                .as_ref()
                .ok_or_else(|| missing("frequency_hz"))?;
            let frequency_hz = positive(ctx, &here("frequency_hz"), f)?;
            let damping_ratio = match &t.damping_ratio {
                Some(z) => {
                    let v = positive(ctx, &here("damping_ratio"), z)?;
                    if v >= 1.0 {
                        return Err(ctx.err(
                            &here("damping_ratio"),
                            z.span(),
                            format!("{v}: an oscillating mode has a damping ratio below 1"),
                        ));
                    }
                    Some(v)
                }
                None => None,
            };
            Ok(Target::Mode(ModeTarget {
                mode: dof.motion_name(&model.station_names),
                dof,
                frequency_hz,
                damping_ratio,
                weight,
            }))
        }
        RawKind::Measured => {
            refuse_foreign(
                ctx,
                i,
                "measured",
                &[
                    ("mode", t.mode.as_ref().map(Spanned::span)),
                    ("frequency_hz", t.frequency_hz.as_ref().map(Spanned::span)),
                    ("damping_ratio", t.damping_ratio.as_ref().map(Spanned::span)),
                ],
            )?;
            let manifest = t.manifest.as_ref().ok_or_else(|| missing("manifest"))?;
            let dir = manifest_dir(ctx, &here("manifest"), manifest, base_dir)?;
            let set = measured::load(&dir)?;
            let channels = t.channels.as_ref().ok_or_else(|| missing("channels"))?;
            if channels.get_ref().is_empty() {
                return Err(ctx.err(&here("channels"), channels.span(), "names no channel"));
            }
            let names = channel_names(&set);
            for c in channels.get_ref() {
                if !names.contains(&c.get_ref().as_str()) {
                    return Err(ctx.err(
                        &here("channels"),
                        c.span(),
                        format!(
                            "no channel `{}` in {}; its channels are {}",
                            c.get_ref(),
                            manifest.get_ref(),
                            names.join(", ")
                        ),
                    ));
                }
            }
            let quantity = *t
                .quantity
                .as_ref()
                .ok_or_else(|| missing("quantity"))?
                .get_ref();
            let band_hz = match (&t.band_hz, quantity) {
                (Some(b), MeasuredQuantity::Psd) => {
                    let (lo, hi) = pair(ctx, &here("band_hz"), b)?;
                    let nyquist = 0.5 / set.dt_s;
                    if lo <= 0.0 || hi > nyquist {
                        return Err(ctx.err(
                            &here("band_hz"),
                            b.span(),
                            format!("[{lo}, {hi}] must lie within (0, {nyquist}] Hz"),
                        ));
                    }
                    (lo, hi)
                }
                (Some(b), _) => {
                    return Err(ctx.err(
                        &here("band_hz"),
                        b.span(),
                        "belongs to a `quantity = \"psd\"` target",
                    ));
                }
                (None, _) => DEFAULT_BAND_HZ,
            };
            Ok(Target::Measured(MeasuredTarget {
                manifest: manifest.get_ref().clone(),
                set: Box::new(set),
                channels: channels
                    .get_ref()
                    .iter()
                    .map(|c| c.get_ref().clone())
                    .collect(),
                quantity,
                band_hz,
                weight,
            }))
        }
    }
}

/// The folder of a measurement set from `manifest = "…/manifest.toml"` or
/// `manifest = "…/folder"`, relative to `base_dir`.
fn manifest_dir(
    ctx: &FileCtx,
    path: &str,
    manifest: &Spanned<String>,
    base_dir: &Path,
) -> Result<PathBuf, InputError> {
    let p = base_dir.join(manifest.get_ref());
    if p.is_dir() {
        return Ok(p);
    }
    let is_manifest = p.file_name().is_some_and(|n| n == MANIFEST_FILE);
    if is_manifest && p.is_file() {
        return Ok(p.parent().unwrap_or(Path::new(".")).to_path_buf());
    }
    Err(ctx.err(
        path,
        manifest.span(),
        if is_manifest || !p.exists() {
            format!(
                "no measurement set at {} (a set's {MANIFEST_FILE} or its folder, relative to this file's folder)",
                p.display()
            )
        } else {
            format!("{} is not a set's {MANIFEST_FILE} or its folder", p.display())
        },
    ))
}

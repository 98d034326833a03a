//! `trackride course list|show|check`.

use anyhow::Result;
use trackride::terrain::{BUILTIN_COURSES, Course, CourseKind, Surface};

use crate::CourseAction;

pub fn run(action: CourseAction) -> Result<()> {
    match action {
        CourseAction::List => {
            for (name, _) in BUILTIN_COURSES {
                let c = Course::builtin(name).expect("embedded course");
                outln!("{name:<10} {}", c.description.as_deref().unwrap_or(""));
            }
            Ok(())
        }
        CourseAction::Show { name } => match BUILTIN_COURSES.iter().find(|(n, _)| *n == name) {
            Some((_, text)) => {
                out!("{text}");
                Ok(())
            }
            None => {
                let names: Vec<&str> = BUILTIN_COURSES.iter().map(|(n, _)| *n).collect();
                usage_bail!(
                    "no embedded course `{name}`; embedded: {}",
                    names.join(", ")
                )
            }
        },
        CourseAction::Check { file } => {
            let c = Course::from_file(&file)?;
            out!("{}", summary(&file.display().to_string(), &c));
            Ok(())
        }
    }
}

/// A short description of a valid course.
pub fn summary(file: &str, c: &Course) -> String {
    let mut s = format!("{file}: valid course file\n");
    s += &format!("  name       {}\n", c.name);
    s += &format!("  kind       {}\n", c.kind.label());
    s += &format!(
        "  length     {:.1} m after a {:.1} m flat run-in\n",
        c.length_m, c.run_in_m
    );
    match (&c.kind, &c.surface) {
        (_, Surface::Sine(sine)) => {
            s += &format!(
                "  sine       λ = {} m, amplitude {} m, right phase {:.1}°, fade {} m\n",
                sine.wavelength_m,
                sine.amplitude_m,
                sine.right_phase_rad.to_degrees(),
                sine.fade_m
            );
        }
        (_, Surface::Bumps(list)) => {
            let b = list.bumps();
            let hmax = b.iter().map(|x| x.height_m.abs()).fold(0.0, f64::max);
            s += &format!("  bumps      {} (highest {:.3} m)\n", b.len(), hmax);
        }
        (CourseKind::Iso8608(spec), Surface::Tabulated(t)) => {
            let n = t.left_m.len() as f64;
            let rms = |v: &[f64]| (v.iter().map(|h| h * h).sum::<f64>() / n).sqrt();
            s += &format!(
                "  ISO 8608   G_d(n0) = {:.3e} m³, waviness {}, band {:?} cycle/m, seed {}; RMS left {:.4} m, right {:.4} m (band integral {:.4} m)\n",
                spec.gd_n0_m3,
                spec.waviness,
                spec.band_cycles_per_m,
                spec.seed,
                rms(&t.left_m),
                rms(&t.right_m),
                spec.band_variance_m2().sqrt()
            );
        }
        (_, Surface::Tabulated(t)) => {
            s += &format!("  profile    {} points\n", t.distance_m.len());
        }
    }
    if let Some(l) = c.envelope_length_m {
        s += &format!("  enveloping contact length {l} m\n");
    }
    s
}

//! `trackride calibrate CALIBRATION.toml`: fit vehicle parameters to modal
//! and measured targets ([`trackride::study::calibrate`]); print the
//! before/after table, the parameters with standard errors, the correlation
//! matrix and the warnings; write `calibrated.toml` and `calibration.json`.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use trackride::study::calibrate::{self, Calibration};

use super::{pretty_json, print_json};
use crate::output::OutputDir;
use crate::table::{Align, Table};

#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// Calibration file (TOML): the vehicle, the free parameters with their bounds, the targets.
    #[arg(value_name = "CALIBRATION.toml")]
    pub file: PathBuf,
    /// Output folder for calibrated.toml and calibration.json.
    #[arg(long, default_value = "trackride-calibration", value_name = "DIR")]
    pub out: PathBuf,
    /// Write into an existing folder that trackride did not create.
    #[arg(long)]
    pub force: bool,
    /// Print calibration.json instead of tables.
    #[arg(long)]
    pub json: bool,
}

/// A number with four significant digits, in plain or exponent form.
fn sig(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{x:.3e}")
    } else {
        let decimals = if a == 0.0 {
            0
        } else {
            (3 - a.log10().floor() as i32).max(0) as usize
        };
        format!("{x:.decimals$}")
    }
}

/// `+1.23 %` for a relative residual.
fn pct(r: f64) -> String {
    format!("{:+.2} %", 100.0 * r)
}

/// The calibration as tables.
fn print_tables(c: &Calibration) {
    outln!(
        "calibration {}: vehicle {}, {} parameters, {} compared quantities ({} residuals)",
        c.file,
        c.vehicle,
        c.parameters.len(),
        c.targets.len(),
        c.residual_count
    );
    outln!(
        "{}: {} after {} iterations ({} model evaluations); cost {} → {}",
        if c.converged {
            "converged"
        } else {
            "NOT converged"
        },
        c.termination.describe(),
        c.iterations,
        c.evaluations,
        sig(c.cost_initial),
        sig(c.cost_final)
    );
    outln!();
    let mut t = Table::new(
        &[
            "target",
            "unit",
            "target",
            "initial",
            "fitted",
            "residual before",
            "after",
        ],
        &[
            Align::Left,
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
        ],
    );
    for r in &c.targets {
        t.row(vec![
            r.name.clone(),
            r.unit.to_string(),
            sig(r.target),
            sig(r.initial),
            sig(r.fitted),
            pct(r.residual_initial),
            pct(r.residual_fitted),
        ]);
    }
    out!("{}", t.render());
    outln!();
    let mut p = Table::new(
        &["#", "parameter", "initial", "fitted", "std error", "bounds"],
        &[
            Align::Right,
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Left,
        ],
    );
    for (k, q) in c.parameters.iter().enumerate() {
        let name = if q.kind == "scale" {
            format!("{} (factor)", q.path)
        } else {
            q.path.clone()
        };
        p.row(vec![
            format!("{}", k + 1),
            name,
            sig(q.initial),
            sig(q.fitted),
            q.std_error.map_or("—".into(), sig),
            format!(
                "[{}, {}]{}",
                sig(q.bounds[0]),
                sig(q.bounds[1]),
                q.at_bound.map_or(String::new(), |b| format!(" on {b}"))
            ),
        ]);
    }
    out!("{}", p.render());
    if let Some(r) = &c.correlation
        && r.len() > 1
    {
        outln!();
        outln!("correlation of the fitted parameters:");
        let mut head = vec!["#".to_string()];
        head.extend((1..=r.len()).map(|k| k.to_string()));
        let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
        let mut m = Table::new(&head_ref, &vec![Align::Right; head.len()]);
        for (i, row) in r.iter().enumerate() {
            let mut cells = vec![(i + 1).to_string()];
            cells.extend(row.iter().map(|v| format!("{v:+.3}")));
            m.row(cells);
        }
        out!("{}", m.render());
    }
    for w in &c.warnings {
        outln!("warning: {w}");
    }
}

/// Run the command.
///
/// # Errors
/// A bad calibration file (exit 2), an output folder trackride may not
/// write, or a failed fit.
pub fn run(args: &CalibrateArgs) -> Result<()> {
    let spec = calibrate::load(&args.file)?;
    let mut out = OutputDir::prepare(&args.out, args.force)?;
    let c = calibrate::calibrate(&spec)?;
    let json = pretty_json(&c)?;
    let toml = format!(
        "# Vehicle file written by `trackride calibrate {}`: the fitted fields carry\n# their provenance in `source`.\n{}",
        args.file.display(),
        c.document.to_toml()
    );
    out.write_all(&[
        ("calibrated.toml", toml.as_bytes()),
        ("calibration.json", json.as_bytes()),
    ])?;
    for k in out.finish()? {
        eprintln!("warning: {k}");
    }
    if args.json {
        return print_json(&c);
    }
    print_tables(&c);
    outln!(
        "\nwrote calibrated.toml and calibration.json in {}",
        out.path().display()
    );
    Ok(())
}

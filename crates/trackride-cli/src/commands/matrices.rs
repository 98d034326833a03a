//! `trackride matrices`: the assembled system matrices.

use anyhow::Result;
use serde::Serialize;
use trackride::linalg::Matrix;
use trackride::{Model, Vehicle};

use super::print_json;

/// `trackride matrices --json`: the equations of motion
/// `M q̈ + C q̇ + K q = K_r r + C_r ṙ`, matrices as rows.
#[allow(non_snake_case)]
#[derive(Serialize)]
struct MatricesJson<'a> {
    vehicle: &'a str,
    dofs: &'a [String],
    stations: &'a [String],
    M: Vec<Vec<f64>>,
    C: Vec<Vec<f64>>,
    K: Vec<Vec<f64>>,
    K_r: Vec<Vec<f64>>,
    C_r: Vec<Vec<f64>>,
}

pub fn run(v: &Vehicle, json: bool) -> Result<()> {
    let m = Model::from_vehicle(v);
    if json {
        return print_json(&MatricesJson {
            vehicle: &v.name,
            dofs: &m.dof_ids,
            stations: &m.station_names,
            M: m.M.to_rows(),
            C: m.C.to_rows(),
            K: m.K.to_rows(),
            K_r: m.K_r.to_rows(),
            C_r: m.C_r.to_rows(),
        });
    }
    outln!(
        "{}: {} DOF, {} road inputs. Equations of motion M q̈ + C q̇ + K q = K_r r + C_r ṙ",
        v.name,
        m.n_dofs(),
        m.n_stations()
    );
    outln!("DOFs: {}", m.dof_ids.join(", "));
    outln!("Road inputs: {}\n", m.station_names.join(", "));
    for (name, unit, mat, cols) in [
        ("M (diagonal)", "kg, kg·m²", &m.M, &m.dof_ids),
        ("K", "N/m, N, N·m/rad", &m.K, &m.dof_ids),
        ("C", "N·s/m, N·s, N·m·s/rad", &m.C, &m.dof_ids),
        ("K_r", "N/m of road", &m.K_r, &m.station_names),
        ("C_r", "N·s/m of road", &m.C_r, &m.station_names),
    ] {
        outln!("{name} [{unit}]");
        out!("{}", render(mat, &m.dof_ids, cols));
        outln!();
    }
    outln!("Elements ({}):", m.elements.len());
    for e in &m.elements {
        outln!(
            "  {:<28} k = {:>12.1} N/m  c = {:>9.2} N·s/m",
            e.label(),
            e.stiffness_n_per_m(),
            e.damping_n_s_per_m()
        );
    }
    Ok(())
}

/// The matrix with its rows and columns labelled by the names `--json`
/// gives (`dofs`, `stations`), each column as wide as its longest entry.
fn render(m: &Matrix, rows: &[String], cols: &[String]) -> String {
    let cell = |x: f64| {
        if x == 0.0 {
            "0".to_string()
        } else {
            format!("{x:.4e}")
        }
    };
    let row_w = rows.iter().map(|r| r.chars().count()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..m.cols())
        .map(|j| {
            let data = (0..m.rows())
                .map(|i| cell(m[(i, j)]).len())
                .max()
                .unwrap_or(1);
            data.max(cols[j].chars().count())
        })
        .collect();
    let mut s = format!("{:>row_w$}", "");
    for (c, w) in cols.iter().zip(&widths) {
        s += &format!("  {c:>w$}");
    }
    s.push('\n');
    for (i, r) in rows.iter().enumerate() {
        s += &format!("{r:<row_w$}");
        for (j, w) in widths.iter().enumerate() {
            s += &format!("  {:>w$}", cell(m[(i, j)]));
        }
        s.push('\n');
    }
    s
}

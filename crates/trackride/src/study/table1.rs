//! The suspension types of a vehicle and the paper's Table 1 damper rates
//! that belong to each.

use crate::paper;
use crate::vehicle::{Station, Vehicle};

/// Stations grouped by suspension type, in order of first appearance.
pub fn suspension_types(v: &Vehicle) -> Vec<(String, Vec<&Station>)> {
    let mut out: Vec<(String, Vec<&Station>)> = Vec::new();
    for s in &v.stations {
        match out.iter_mut().find(|(n, _)| *n == s.suspension_type) {
            Some((_, list)) => list.push(s),
            None => out.push((s.suspension_type.clone(), vec![s])),
        }
    }
    out
}

/// The paper's Table 1 row for a suspension type, (compression, rebound)
/// wheel rates in N·s/m: by the paper station numbers (1–2 or 6) of its
/// stations, for a 6 + 6 vehicle; `None` otherwise.
pub fn table1_row(v: &Vehicle, list: &[&Station]) -> Option<(f64, f64)> {
    if v.stations.len() != 12 {
        return None;
    }
    let nums: Vec<usize> = list.iter().map(|s| s.number).collect();
    if nums.contains(&1) || nums.contains(&2) {
        Some((
            paper::TABLE1_DAMPER_RATES_N_S_PER_M[0].1,
            paper::TABLE1_DAMPER_RATES_N_S_PER_M[0].2,
        ))
    } else if nums.contains(&6) {
        Some((
            paper::TABLE1_DAMPER_RATES_N_S_PER_M[1].1,
            paper::TABLE1_DAMPER_RATES_N_S_PER_M[1].2,
        ))
    } else {
        None
    }
}

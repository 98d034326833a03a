//! Which mode of the model answers each row of the paper's Table 4, and
//! which station each weighbridge load of Table 6 belongs to.

use serde::Serialize;

use crate::modal::{self, DampedMode, UndampedMode};
use crate::model::{Dof, Model};
use crate::paper;
use crate::vehicle::Vehicle;

/// A row of Table 4 with the matching undamped and damped modes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Table4Match {
    /// Paper row label.
    pub label: &'static str,
    /// Paper frequency, Hz.
    pub paper_hz: f64,
    /// The DOF the row names (serialised as its index in `q`).
    pub dof: Dof,
    /// Index into the undamped modes.
    pub undamped: Option<usize>,
    /// Index into the damped modes.
    pub damped: Option<usize>,
}

/// Pair each Table 4 row with the undamped and the damped (oscillatory)
/// mode in which its DOF has the largest kinetic-energy share, each mode
/// used once ([`modal::assign_modes_to_dofs`]). Rows whose DOF the model
/// lacks (fewer stations) are left out.
pub fn match_table4(model: &Model, und: &[UndampedMode], dam: &[DampedMode]) -> Vec<Table4Match> {
    let rows: Vec<_> = paper::TABLE4_NATURAL_FREQUENCIES
        .iter()
        .filter_map(|(label, target, hz)| target.dof(model.n_stations()).map(|d| (*label, *hz, d)))
        .collect();
    let dofs: Vec<Dof> = rows.iter().map(|r| r.2).collect();
    let us: Vec<&[f64]> = und.iter().map(|m| m.energy_shares.as_slice()).collect();
    let osc: Vec<usize> = (0..dam.len()).filter(|&i| dam[i].oscillatory).collect();
    let ds: Vec<&[f64]> = osc
        .iter()
        .map(|&i| dam[i].energy_shares.as_slice())
        .collect();
    let ua = modal::assign_modes_to_dofs(&us, &dofs);
    let da = modal::assign_modes_to_dofs(&ds, &dofs);
    rows.iter()
        .zip(ua.iter().zip(&da))
        .map(|(r, (u, d))| Table4Match {
            label: r.0,
            paper_hz: r.1,
            dof: r.2,
            undamped: *u,
            damped: d.map(|k| osc[k]),
        })
        .collect()
}

/// Table 6 load of station `station` (index into `v.stations`), N: the k-th
/// station of its side is compared with the paper's station k (the paper
/// weighed one side); `None` beyond the paper's six.
pub fn table6(v: &Vehicle, station: usize) -> Option<f64> {
    let s = &v.stations[station];
    let k = v.side_stations(s.side).position(|t| t.number == s.number)?;
    paper::TABLE6_STATIC_WHEEL_LOADS_N.get(k).copied()
}

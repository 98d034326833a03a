//! Which mode of the model answers each row of the paper's Table 4, and
//! which station each weighbridge load of Table 6 belongs to.
//!
//! Road wheels of equal mass and rate hop at one frequency: the eigensolver
//! returns an arbitrary basis of that degenerate subspace, so one mode of it
//! may hold station R6 most and the next L6. The matching therefore works on
//! clusters of modes whose frequencies agree within [`DEGENERATE_REL_GAP`]:
//! a DOF's share of a cluster is the sum of its shares over the cluster's
//! modes (the mass-weighted projection of the DOF on the subspace, the same
//! for every basis of it), a cluster answers at most as many rows as it has
//! modes, and a row is only answered by a cluster in which its DOF is a
//! member (at least [`MEMBER_FRACTION`] of the cluster's largest share).
//! Each mode is used once; a matched row names its cluster by its members
//! (`wheel group L2–L4, R2–R4 bounce, 3.71 Hz, 3 modes`, `wheels L6, R6
//! bounce`), so a row is never answered by a mode named after the other
//! side alone.

use serde::Serialize;

use crate::modal::{DampedMode, UndampedMode};
use crate::model::{Dof, Model};
use crate::paper;
use crate::vehicle::Vehicle;

/// Neighbouring modes (in frequency order) whose frequencies differ by at
/// most this fraction of the lower one form one degenerate cluster.
pub const DEGENERATE_REL_GAP: f64 = 1e-3;

/// A DOF is a member of a cluster when its share of the cluster is at least
/// this fraction of the largest share of any DOF in it.
pub const MEMBER_FRACTION: f64 = 1.0 / 3.0;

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
    /// What the matched undamped mode is, by its cluster's members: the
    /// mode's own name for a distinct hull or seat mode, `wheel L1 bounce`,
    /// `wheels L6, R6 bounce`, or `wheel group L2–L4, R2–R4 bounce, 3.71 Hz,
    /// 3 modes` for a degenerate cluster. `None` when unmatched.
    pub undamped_name: Option<String>,
    /// Number of undamped modes in the matched cluster (1: a distinct mode;
    /// 0: unmatched).
    pub undamped_cluster: usize,
}

/// The modes of one kind (undamped, or oscillatory damped) as the matching
/// sees them.
struct ModeSet<'a> {
    /// Frequency of each mode, Hz.
    freq_hz: Vec<f64>,
    /// Energy shares of each mode, indexed by [`Dof::index`].
    shares: Vec<&'a [f64]>,
    /// The mode's own name.
    names: Vec<&'a str>,
}

/// Modes of (near-)equal frequency, and each DOF's share of them.
#[derive(Clone, Debug, PartialEq)]
struct Cluster {
    /// Indices into the [`ModeSet`], in frequency order.
    modes: Vec<usize>,
    /// Σ over the cluster's modes of each DOF's share.
    share: Vec<f64>,
}

impl Cluster {
    /// Whether `d` is a member: its share at least [`MEMBER_FRACTION`] of
    /// the largest.
    fn is_member(&self, d: Dof) -> bool {
        let top = self.share.iter().fold(0.0f64, |a, &b| a.max(b));
        top > 0.0 && self.share[d.index()] >= MEMBER_FRACTION * top
    }

    /// The DOF with the largest share.
    fn dominant(&self) -> Dof {
        let mut best = 0;
        for (j, &s) in self.share.iter().enumerate() {
            if s > self.share[best] {
                best = j;
            }
        }
        Dof::from_index(best)
    }
}

/// Group the modes into clusters of frequencies within [`DEGENERATE_REL_GAP`].
fn clusters(set: &ModeSet) -> Vec<Cluster> {
    let mut order: Vec<usize> = (0..set.freq_hz.len()).collect();
    order.sort_by(|&a, &b| set.freq_hz[a].total_cmp(&set.freq_hz[b]));
    let mut out: Vec<Cluster> = Vec::new();
    let mut last_hz = f64::NAN;
    for m in order {
        let f = set.freq_hz[m];
        let joins = (f - last_hz).abs() <= DEGENERATE_REL_GAP * last_hz.abs();
        match out.last_mut() {
            Some(c) if joins => {
                c.modes.push(m);
                for (a, b) in c.share.iter_mut().zip(set.shares[m]) {
                    *a += b;
                }
            }
            _ => out.push(Cluster {
                modes: vec![m],
                share: set.shares[m].to_vec(),
            }),
        }
        last_hz = f;
    }
    out
}

/// The side part of a station name: its letters before the number (`L`
/// of `L3`).
fn side_prefix(name: &str) -> &str {
    name.trim_end_matches(|c: char| c.is_ascii_digit())
}

/// Station names of `wheels` (0-based station indices, ascending): runs of
/// three or more consecutive stations of one side as `first–last`, others
/// listed, joined by commas (`L2–L4, R2–R4`, `L6, R6`).
fn station_list(wheels: &[usize], names: &[String]) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < wheels.len() {
        let mut j = i;
        while j + 1 < wheels.len()
            && wheels[j + 1] == wheels[j] + 1
            && side_prefix(&names[wheels[j + 1]]) == side_prefix(&names[wheels[i]])
        {
            j += 1;
        }
        if j - i >= 2 {
            parts.push(format!("{}–{}", names[wheels[i]], names[wheels[j]]));
        } else {
            parts.extend(wheels[i..=j].iter().map(|&w| names[w].clone()));
        }
        i = j + 1;
    }
    parts.join(", ")
}

/// What a cluster is: a distinct hull or seat mode keeps its own name;
/// wheel modes are named by their member wheels, a degenerate cluster with
/// its frequency and number of modes.
fn cluster_name(c: &Cluster, set: &ModeSet, station_names: &[String]) -> String {
    let first = c.modes[0];
    let n = c.modes.len();
    let f = set.freq_hz[first];
    if !c.dominant().is_wheel() {
        let own = set.names[first];
        return if n == 1 {
            own.to_string()
        } else {
            format!("{own} group, {f:.2} Hz, {n} modes")
        };
    }
    let wheels: Vec<usize> = (0..station_names.len())
        .filter(|&k| c.is_member(Dof::wheel(k)))
        .collect();
    let list = station_list(&wheels, station_names);
    if n > 1 {
        format!("wheel group {list} bounce, {f:.2} Hz, {n} modes")
    } else if wheels.len() > 1 {
        format!("wheels {list} bounce")
    } else {
        format!("wheel {list} bounce")
    }
}

/// One answer of [`assign`]: the mode and its cluster.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Assigned {
    /// Index into the [`ModeSet`].
    mode: usize,
    /// Index into the clusters.
    cluster: usize,
}

/// Pair each DOF of `rows` with a distinct mode: candidates (row, cluster)
/// where the row's DOF is a member of the cluster, taken greedily by the
/// largest share of the DOF in the cluster (ties: earlier row, lower
/// cluster), each cluster answering at most as many rows as it has modes;
/// inside a cluster the unused mode with the largest share of the DOF.
/// `None` for a row no cluster with a free mode has as a member.
fn assign(clusters: &[Cluster], set: &ModeSet, rows: &[Dof]) -> Vec<Option<Assigned>> {
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (r, &d) in rows.iter().enumerate() {
        for (k, c) in clusters.iter().enumerate() {
            if c.is_member(d) {
                cand.push((c.share[d.index()], r, k));
            }
        }
    }
    // Stable sort: ties stay in (row, cluster) order.
    cand.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out: Vec<Option<Assigned>> = vec![None; rows.len()];
    let mut used = vec![false; set.freq_hz.len()];
    for (_, r, k) in cand {
        if out[r].is_some() {
            continue;
        }
        let d = rows[r].index();
        let mut best: Option<usize> = None;
        for &m in &clusters[k].modes {
            if !used[m] && best.is_none_or(|b| set.shares[m][d] > set.shares[b][d]) {
                best = Some(m);
            }
        }
        if let Some(m) = best {
            used[m] = true;
            out[r] = Some(Assigned {
                mode: m,
                cluster: k,
            });
        }
    }
    out
}

/// Pair each Table 4 row with the undamped and the damped (oscillatory)
/// mode that answers it: each mode used once, a degenerate cluster of modes
/// (frequencies within [`DEGENERATE_REL_GAP`]) treated as one subspace, and
/// a row answered only by a cluster that has its DOF as a member (see the
/// module documentation). Rows whose DOF the model lacks (fewer stations)
/// are left out.
pub fn match_table4(model: &Model, und: &[UndampedMode], dam: &[DampedMode]) -> Vec<Table4Match> {
    let rows: Vec<_> = paper::TABLE4_NATURAL_FREQUENCIES
        .iter()
        .filter_map(|(label, target, hz)| target.dof(model.n_stations()).map(|d| (*label, *hz, d)))
        .collect();
    let dofs: Vec<Dof> = rows.iter().map(|r| r.2).collect();
    let us = ModeSet {
        freq_hz: und.iter().map(|m| m.frequency_hz).collect(),
        shares: und.iter().map(|m| m.energy_shares.as_slice()).collect(),
        names: und.iter().map(|m| m.name.as_str()).collect(),
    };
    let osc: Vec<usize> = (0..dam.len()).filter(|&i| dam[i].oscillatory).collect();
    let ds = ModeSet {
        freq_hz: osc.iter().map(|&i| dam[i].frequency_hz).collect(),
        shares: osc
            .iter()
            .map(|&i| dam[i].energy_shares.as_slice())
            .collect(),
        names: osc.iter().map(|&i| dam[i].name.as_str()).collect(),
    };
    let uc = clusters(&us);
    let dc = clusters(&ds);
    let ua = assign(&uc, &us, &dofs);
    let da = assign(&dc, &ds, &dofs);
    rows.iter()
        .zip(ua.iter().zip(&da))
        .map(|(r, (u, d))| Table4Match {
            label: r.0,
            paper_hz: r.1,
            dof: r.2,
            undamped: u.map(|a| a.mode),
            damped: d.map(|a| osc[a.mode]),
            undamped_name: u.map(|a| cluster_name(&uc[a.cluster], &us, &model.station_names)),
            undamped_cluster: u.map_or(0, |a| uc[a.cluster].modes.len()),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Stations L1–L6, R1–R6 (paper order).
    fn names() -> Vec<String> {
        ["L", "R"]
            .iter()
            .flat_map(|s| (1..=6).map(move |k| format!("{s}{k}")))
            .collect()
    }

    /// Shares of a 16-DOF model from (DOF, share) pairs.
    fn shares(parts: &[(Dof, f64)]) -> Vec<f64> {
        let mut s = vec![0.0; Dof::count(12)];
        for &(d, x) in parts {
            s[d.index()] = x;
        }
        s
    }

    fn matched(set: &ModeSet, rows: &[Dof]) -> Vec<Option<(usize, String, usize)>> {
        let c = clusters(set);
        assign(&c, set, rows)
            .into_iter()
            .map(|a| {
                a.map(|a| {
                    let cl = &c[a.cluster];
                    (a.mode, cluster_name(cl, set, &names()), cl.modes.len())
                })
            })
            .collect()
    }

    fn set<'a>(freq_hz: &[f64], shares: &'a [Vec<f64>], names: &'a [&'a str]) -> ModeSet<'a> {
        ModeSet {
            freq_hz: freq_hz.to_vec(),
            shares: shares.iter().map(Vec::as_slice).collect(),
            names: names.to_vec(),
        }
    }

    #[test]
    fn a_row_is_never_answered_by_a_mode_of_the_other_side_alone() {
        // The first-come greedy pairing gave R6 the 0.55 mode and then L6 the
        // other one, whose largest share is R6's: "wheel station 6 → wheel R6".
        let (l6, r6) = (Dof::wheel(5), Dof::wheel(11));
        let sh = vec![
            shares(&[(r6, 0.55), (l6, 0.40), (Dof::HULL_PITCH, 0.05)]),
            shares(&[(r6, 0.40), (l6, 0.35), (Dof::HULL_ROLL, 0.25)]),
        ];
        let s = set(&[6.10, 6.25], &sh, &["wheel R6 bounce", "wheel R6 bounce"]);
        let m = matched(&s, &[l6, r6]);
        let (ml, nl, _) = m[0].clone().expect("L6 matched");
        let (mr, nr, _) = m[1].clone().expect("R6 matched");
        assert_ne!(ml, mr, "one mode for two rows");
        assert_eq!(nl, "wheels L6, R6 bounce");
        assert_eq!(nr, "wheels L6, R6 bounce");
    }

    #[test]
    fn a_degenerate_cluster_is_named_as_a_group_and_used_once_per_mode() {
        // Six equal wheels: three modes at one frequency hold them in an
        // arbitrary mixture; three more, coupled to the hull, lie above.
        let w: Vec<Dof> = [1, 2, 3, 7, 8, 9].into_iter().map(Dof::wheel).collect();
        let mix = |a: [f64; 6]| {
            let t: f64 = a.iter().sum();
            shares(
                &w.iter()
                    .zip(a)
                    .map(|(&d, x)| (d, x / t))
                    .collect::<Vec<_>>(),
            )
        };
        let mut sh = vec![
            mix([0.30, 0.05, 0.20, 0.15, 0.20, 0.10]),
            mix([0.05, 0.30, 0.10, 0.20, 0.15, 0.20]),
            mix([0.15, 0.15, 0.20, 0.15, 0.15, 0.20]),
        ];
        for extra in [Dof::HULL_BOUNCE, Dof::HULL_PITCH, Dof::HULL_ROLL] {
            let mut s = mix([1.0; 6]);
            for x in &mut s {
                *x *= 0.9;
            }
            s[extra.index()] = 0.1;
            sh.push(s);
        }
        let f = [3.7100, 3.7101, 3.7102, 3.9, 4.3, 4.8];
        let s = set(&f, &sh, &["wheel L2 bounce"; 6]);
        let m = matched(&s, &w);
        let mut modes: Vec<usize> = m.iter().map(|x| x.clone().expect("matched").0).collect();
        modes.sort_unstable();
        modes.dedup();
        assert_eq!(modes.len(), 6, "every row its own mode");
        let in_group = m
            .iter()
            .flatten()
            .filter(|x| x.1 == "wheel group L2–L4, R2–R4 bounce, 3.71 Hz, 3 modes")
            .count();
        assert_eq!(in_group, 3, "{m:?}");
        // The others are the coupled modes, named by all six wheels.
        assert!(
            m.iter()
                .flatten()
                .filter(|x| x.2 == 1)
                .all(|x| x.1 == "wheels L2–L4, R2–R4 bounce"),
            "{m:?}"
        );
    }

    #[test]
    fn a_clusters_shares_do_not_depend_on_the_basis_the_solver_returned() {
        // Two unit masses of one frequency: any rotation of the basis gives
        // the same cluster (shares cos² θ, sin² θ per mode, summing to 1).
        let (a, b) = (Dof::wheel(0), Dof::wheel(6));
        for theta in [0.0f64, 0.3, 0.785, 1.2] {
            let (c2, s2) = (theta.cos().powi(2), theta.sin().powi(2));
            let sh = vec![shares(&[(a, c2), (b, s2)]), shares(&[(a, s2), (b, c2)])];
            let s = set(&[5.0, 5.0], &sh, &["x", "y"]);
            let c = clusters(&s);
            assert_eq!(c.len(), 1);
            assert!((c[0].share[a.index()] - 1.0).abs() < 1e-12);
            assert!((c[0].share[b.index()] - 1.0).abs() < 1e-12);
            let m = matched(&s, &[a, b]);
            assert_eq!(
                m[0].clone().unwrap().1,
                "wheel group L1, R1 bounce, 5.00 Hz, 2 modes"
            );
            assert_ne!(m[0].clone().unwrap().0, m[1].clone().unwrap().0);
        }
    }

    #[test]
    fn station_ranges() {
        let n = names();
        assert_eq!(station_list(&[1, 2, 3, 7, 8, 9], &n), "L2–L4, R2–R4");
        assert_eq!(station_list(&[5, 11], &n), "L6, R6");
        assert_eq!(station_list(&[0, 1], &n), "L1, L2");
        assert_eq!(station_list(&[0], &n), "L1");
        // A run never crosses from one side to the other.
        assert_eq!(
            station_list(&[0, 4, 5, 6, 10, 11], &n),
            "L1, L5, L6, R1, R5, R6"
        );
    }

    #[test]
    fn bmp2_table4_rows_get_distinct_modes_of_their_own_side() {
        let v = Vehicle::bmp2();
        let model = Model::from_vehicle(&v);
        let und = crate::modal::undamped(&model).unwrap();
        let dam = crate::modal::damped(&model).unwrap();
        let m = match_table4(&model, &und, &dam);
        assert_eq!(m.len(), 16);
        for pick in [|x: &Table4Match| x.undamped, |x: &Table4Match| x.damped] {
            let mut used: Vec<usize> = m.iter().map(|x| pick(x).expect("matched")).collect();
            used.sort_unstable();
            used.dedup();
            assert_eq!(used.len(), 16, "a mode answers two rows");
        }
        for x in &m {
            let name = x.undamped_name.as_deref().unwrap();
            if let Some(k) = x.dof.station() {
                let st = &model.station_names[k];
                let named = name.split([',', ' ']).any(|w| w == st)
                    || name.split(' ').any(|w| {
                        w.split_once('–').is_some_and(|(a, b)| {
                            let (ia, ib) = (
                                model.station_names.iter().position(|n| n == a),
                                model
                                    .station_names
                                    .iter()
                                    .position(|n| n == b.trim_end_matches(',')),
                            );
                            matches!((ia, ib), (Some(ia), Some(ib)) if ia <= k && k <= ib)
                        })
                    });
                assert!(named, "{}: {name}", x.label);
            }
        }
        // The hull and seat rows keep the modes' own names.
        assert_eq!(m[0].undamped_name.as_deref(), Some("hull bounce"));
        assert_eq!(m[3].undamped_name.as_deref(), Some("seat bounce"));
    }
}

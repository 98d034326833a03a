//! Damper wheel rates (Eq. 3) from the geometry's suspension ratio against
//! the paper's rounded ratio.

use serde::Serialize;

use crate::vehicle::Vehicle;
use crate::vehicle::derived::damper_wheel_rate_n_s_per_m;

use super::super::table1::suspension_types;

/// Eq. 3 with the geometric and the rounded ratio, for one suspension type.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DamperRate {
    /// The suspension type.
    pub suspension_type: String,
    /// `N = a sin α / (R cos θ)` from the geometry.
    pub ratio_geometry: f64,
    /// The paper's rounded N.
    pub ratio_stated: f64,
    /// Compression wheel rate with the geometric N, N·s/m.
    pub c_geometry_n_s_per_m: f64,
    /// Compression wheel rate with the rounded N, N·s/m.
    pub c_stated_ratio_n_s_per_m: f64,
    /// Compression wheel rate the model uses, N·s/m.
    pub c_used_n_s_per_m: f64,
}

impl DamperRate {
    /// Every suspension type with a damper geometry and a stated ratio.
    pub fn all(v: &Vehicle) -> Vec<Self> {
        let mut out = Vec::new();
        for (name, list) in suspension_types(v) {
            let Some(d) = &list[0].damper else { continue };
            let Some(g) = &d.geometry else { continue };
            let Some(n_st) = g.stated_suspension_ratio.as_ref().map(|n| n.value) else {
                continue;
            };
            out.push(Self {
                suspension_type: name,
                ratio_geometry: g.suspension_ratio(),
                ratio_stated: n_st,
                c_geometry_n_s_per_m: g.compression_wheel_rate_n_s_per_m(),
                c_stated_ratio_n_s_per_m: damper_wheel_rate_n_s_per_m(
                    g.coefficient_compression_n_s_per_m.value,
                    n_st,
                ),
                c_used_n_s_per_m: d.compression_n_s_per_m.value,
            });
        }
        out
    }
}

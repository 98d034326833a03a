//! The torsion-bar wheel rate: Eqs. 1–2 with the paper's geometry against
//! the rate the paper states (after Eq. 2 and in Table 2).

use serde::Serialize;

use crate::paper;
use crate::vehicle::Vehicle;

use super::super::table1::suspension_types;

/// Eqs. 1–2 against the stated rate, for one suspension type.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WheelRate {
    /// The suspension type.
    pub suspension_type: String,
    /// Bar diameter d, m.
    pub bar_diameter_m: f64,
    /// Active bar length l, m.
    pub bar_length_m: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Arm length R, m.
    pub arm_length_m: f64,
    /// Arm angle ϕ, rad.
    pub arm_angle_rad: f64,
    /// Eq. 1: torsional rate `k_θ = π G d⁴ / (32 l)`, N·m/rad.
    pub k_theta_n_m_per_rad: f64,
    /// Eq. 2: wheel rate `k = k_θ / (R cos ϕ)²`, N/m.
    pub k_eq2_n_per_m: f64,
    /// The wheel rate the model uses, N/m.
    pub k_used_n_per_m: f64,
    /// Where the used rate comes from (the file's note).
    pub k_used_source: String,
    /// The paper's stated rate, N/m.
    pub paper_stated_n_per_m: f64,
    /// The bar length that gives the stated rate (`l ∝ 1/k`), m.
    pub bar_length_for_stated_m: f64,
    /// The bar diameter that gives the stated rate (`d ∝ k^¼`), m.
    pub bar_diameter_for_stated_m: f64,
    /// The `cos ϕ` that would give the stated rate (above 1: no angle does).
    pub cos_arm_angle_for_stated: f64,
}

impl WheelRate {
    /// The first suspension type with a torsion-bar geometry, if any.
    pub fn of(v: &Vehicle) -> Option<Self> {
        for (name, list) in suspension_types(v) {
            let sp = &list[0].spring;
            if let Some(g) = &sp.geometry {
                let kt = g.torsional_rate_n_m_per_rad();
                let k = g.wheel_rate_n_per_m();
                let stated = paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M;
                return Some(Self {
                    suspension_type: name,
                    bar_diameter_m: g.bar_diameter_m.value,
                    bar_length_m: g.bar_length_m.value,
                    shear_modulus_pa: g.shear_modulus_pa.value,
                    arm_length_m: g.arm_length_m.value,
                    arm_angle_rad: g.arm_angle_rad.value,
                    k_theta_n_m_per_rad: kt,
                    k_eq2_n_per_m: k,
                    k_used_n_per_m: sp.wheel_rate_n_per_m.value,
                    k_used_source: sp.wheel_rate_n_per_m.source_or_unstated().to_string(),
                    paper_stated_n_per_m: stated,
                    bar_length_for_stated_m: g.bar_length_m.value * k / stated,
                    bar_diameter_for_stated_m: g.bar_diameter_m.value * (stated / k).powf(0.25),
                    cos_arm_angle_for_stated: (kt / stated).sqrt() / g.arm_length_m.value,
                });
            }
        }
        None
    }
}

//! Differences in the paper's rates and loads: the torsion-bar wheel rate,
//! the damper rates, Eq. 10 and the strain calibration.

use trackride::paper;
use trackride::study::differences::{DamperRate, Eq10Difference, StrainVsEq10, WheelRate};

use super::{Diff, Rendered, Row, Values, pct};
use crate::render::grouped;

/// Eq. 2 against the stated torsion-bar wheel rate.
pub(super) fn wheel_rate(w: &WheelRate) -> Rendered<'_> {
    let evidence = vec![
        format!(
            "{}: Eq. 1 with d = {} mm, l = {} m, G = {} GPa gives k_θ = {} N·m/rad; Eq. 2 with R = {} m, ϕ = {}° gives k = {} N/m. \
             The paper states {} N/m after Eq. 2 and in Table 2 ({} the formula); the model uses {} N/m ({}).",
            w.suspension_type,
            grouped(1e3 * w.bar_diameter_m, 1),
            w.bar_length_m,
            w.shear_modulus_pa / 1e9,
            grouped(w.k_theta_n_m_per_rad, 0),
            w.arm_length_m,
            grouped(w.arm_angle_rad.to_degrees(), 1),
            grouped(w.k_eq2_n_per_m, 0),
            grouped(w.paper_stated_n_per_m, 0),
            pct(w.paper_stated_n_per_m, w.k_eq2_n_per_m),
            grouped(w.k_used_n_per_m, 0),
            w.k_used_source,
        ),
        format!(
            "No arm angle reproduces the stated rate (it needs cos ϕ = {:.3} > 1); a bar of {:.3} m instead of {} m, or {:.1} mm instead of {} mm, would.",
            w.cos_arm_angle_for_stated,
            w.bar_length_for_stated_m,
            w.bar_length_m,
            1e3 * w.bar_diameter_for_stated_m,
            grouped(1e3 * w.bar_diameter_m, 1)
        ),
    ];
    let diff = Diff {
        id: "wheel_rate",
        title: format!(
            "Torsion-bar wheel rate: Eq. 2 gives {} N/m, the paper states {} N/m",
            grouped(w.k_eq2_n_per_m, 0),
            grouped(paper::STATED_TORSION_BAR_WHEEL_RATE_N_PER_M, 0)
        ),
        evidence,
        explanation: "The paper's stated rate does not follow from its own Eq. 1–2 and geometry; one of its inputs (most likely the active bar length, or the bar diameter) \
                      differs from the vehicle's. The default vehicle uses the stated 75,530 N/m, as the paper's model did, and keeps the geometry as a comparison-only record."
            .into(),
        values: Values::WheelRate(w),
    };
    let rows = vec![Row::new(
        "torsion-bar wheel rate",
        "k from Eq. 2 with the paper's geometry vs stated",
        w.k_eq2_n_per_m,
        w.paper_stated_n_per_m,
        0,
        "N/m",
    )];
    Rendered::new(diff, rows)
}

/// Damper wheel rates from the geometric against the rounded ratio.
pub(super) fn damper_rates(list: &[DamperRate]) -> Rendered<'_> {
    let mut evidence = Vec::new();
    let mut rows = Vec::new();
    for d in list {
        evidence.push(format!(
            "{}: N = a sin α / (R cos θ) = {:.4} from the geometry gives c = {} N·s/m; the paper's rounded N = {} gives {} N·s/m, \
             which is its Table 1 value; the model uses {} N·s/m in compression.",
            d.suspension_type,
            d.ratio_geometry,
            grouped(d.c_geometry_n_s_per_m, 2),
            d.ratio_stated,
            grouped(d.c_stated_ratio_n_s_per_m, 2),
            grouped(d.c_used_n_s_per_m, 2)
        ));
        rows.push(Row::new(
            "damper wheel rate",
            format!(
                "c from Eq. 3 with N from geometry vs rounded N, {}",
                d.suspension_type
            ),
            d.c_geometry_n_s_per_m,
            d.c_stated_ratio_n_s_per_m,
            2,
            "N·s/m",
        ));
    }
    let diff = Diff {
        id: "damper_rates",
        title: "Damper wheel rates follow from rounded suspension ratios".into(),
        evidence,
        explanation: "Eq. 3 squares the ratio, so rounding N to two or three figures moves c by up to 1 %. Table 1's rates are reproduced exactly with the rounded ratios; \
                      the model uses Table 1's values."
            .into(),
        values: Values::DamperRates(list),
    };
    Rendered::new(diff, rows)
}

/// Eq. 10 as printed and corrected.
pub(super) fn eq10(d: &Eq10Difference) -> Rendered<'_> {
    let e = &d.eq10.eq10;
    let (c, p, printed) = (d.corrected_n, d.as_printed_n, d.paper_n);
    let closer = if d.corrected_is_closer {
        "the corrected Y² form"
    } else {
        "the printed Y form"
    };
    let diff = Diff {
        id: "eq10",
        title: "Eq. 10 multiplies the damping term by Y, not Y²".into(),
        evidence: vec![format!(
            "With the linear wheel rates (Σk² = {:.4e} (N/m)², Σc² = {:.4e} (N·s/m)²) and ω = {:.4} rad/s: the corrected form gives {} N ({} vs the paper), \
             the printed form {} N ({}). The paper's {} N is closer to {closer}.",
            e.sum_k2,
            e.sum_c2,
            e.omega_rad_per_s,
            grouped(c, 2),
            pct(c, printed),
            grouped(p, 2),
            pct(p, printed),
            grouped(printed, 2)
        )],
        explanation: "Dimensionally the damping term must be ω² c² Y² (a force squared); the printed Y is a typesetting slip. \
                      The remaining gap to 26,647.52 N is within the rounding of the paper's inputs."
            .into(),
        values: Values::Eq10(d),
    };
    let rows = vec![
        Row::new("Eq. 10", "F_T corrected (Y²)", c, printed, 2, "N"),
        Row::new("Eq. 10", "F_T as printed (Y)", p, printed, 2, "N"),
    ];
    Rendered::new(diff, rows)
}

/// The strain-gauge force against Eq. 10.
pub(super) fn strain(x: &StrainVsEq10) -> Rendered<'_> {
    let n4 = &x.station;
    let diff = Diff {
        id: "strain_vs_eq10",
        title: "The strain-gauge force is one station's load, Eq. 10 the sum of twelve".into(),
        evidence: vec![format!(
            "The paper converts the {} µm/m peak at station 4 to {} N, of which {} N is the static load and {} N dynamic, and finds it \"matches\" Eq. 10 \
             ({} N), the dynamic force of all 12 stations together. In the model station {n4} carries {} N static and peaks at {} N on the sine; \
             all stations together peak at {} N of dynamic force.",
            x.paper_peak_ue,
            grouped(x.paper_peak_n, 0),
            grouped(x.paper_static_n, 0),
            grouped(x.paper_dynamic_n, 0),
            grouped(x.paper_eq10_n, 0),
            grouped(x.model_static_n, 0),
            grouped(x.model_peak_n, 0),
            grouped(x.model_total_dynamic_peak_n, 0),
        )],
        explanation: format!(
            "The two numbers measure different things (a total load at one station against a dynamic amplitude summed over twelve), so their agreement \
             ({} N vs {} N) is a coincidence, not a validation. The corrected Eq. 10 gives {} N.",
            grouped(x.paper_peak_n, 0),
            grouped(x.paper_eq10_n, 0),
            grouped(x.eq10_corrected_n, 0)
        ),
        values: Values::Strain(x),
    };
    let rows = vec![Row::new(
        "strain calibration",
        format!("peak load at station 4 ({n4}), sine, linear"),
        x.model_peak_n,
        x.paper_peak_n,
        0,
        "N",
    )];
    Rendered::new(diff, rows)
}

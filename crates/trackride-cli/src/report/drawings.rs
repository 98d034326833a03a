//! Schematic drawings in metres: the station layout (side and top view) and
//! mode shapes (side view, or rear view for roll). The hull outline, heights
//! and wheel radius are schematic; x and y positions are the vehicle's.

use anyhow::Result;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use trackride::Vehicle;
use trackride::modal::UndampedMode;
use trackride::model::Dof;
use trackride::vehicle::Side;

use crate::render::plots::{palette, pe, tag_svg};

const FONT: &str = "sans-serif";
/// Drawn wheel radius, m (schematic: the vehicle file has no wheel size).
const WHEEL_R: f64 = 0.3;
/// Hull bottom and top heights above the ground, m (schematic).
const HULL_BOTTOM: f64 = 0.55;
const HULL_TOP: f64 = 1.6;
/// Drawn height of the CG and the seat, m (schematic).
const CG_Z: f64 = 1.05;
const SEAT_Z: f64 = 1.25;

/// Longitudinal extent of the schematic hull: (rear, front), m.
fn hull_x(v: &Vehicle) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &v.stations {
        lo = lo.min(s.x_m.value);
        hi = hi.max(s.x_m.value);
    }
    lo = lo.min(v.seat.x_m.value);
    hi = hi.max(v.seat.x_m.value);
    (lo - 0.75, hi + 0.95)
}

/// Half width of the schematic hull, m.
fn hull_half_width(v: &Vehicle) -> f64 {
    let b = v
        .stations
        .iter()
        .fold(0.0f64, |m, s| m.max(s.y_m.value.abs()));
    b + 0.2
}

/// Side outline of the schematic hull (x, z), closed.
fn hull_side(v: &Vehicle) -> Vec<(f64, f64)> {
    let (xr, xf) = hull_x(v);
    vec![
        (xr, HULL_BOTTOM + 0.1),
        (xr + 0.15, HULL_BOTTOM),
        (xf - 0.55, HULL_BOTTOM),
        (xf, HULL_BOTTOM + 0.45),
        (xf - 1.0, HULL_TOP),
        (xr + 0.1, HULL_TOP),
        (xr, HULL_TOP - 0.2),
        (xr, HULL_BOTTOM + 0.1),
    ]
}

fn circle(cx: f64, cz: f64, r: f64) -> Vec<(f64, f64)> {
    (0..=32)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 32.0;
            (cx + r * a.cos(), cz + r * a.sin())
        })
        .collect()
}

fn text_style(size: u32, color: RGBColor, h: HPos, v: VPos) -> TextStyle<'static> {
    (FONT, size).into_font().color(&color).pos(Pos::new(h, v))
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Image size for an equal-aspect plot of `dx × dz` metres at `px_per_m`,
/// with label areas and caption.
fn equal_aspect_size(dx: f64, dz: f64, px_per_m: f64, axes: bool) -> (u32, u32) {
    let (extra_w, extra_h) = if axes {
        (60 + 28, 46 + 28 + 34)
    } else {
        (28, 28 + 34)
    };
    (
        (dx * px_per_m).round() as u32 + extra_w,
        (dz * px_per_m).round() as u32 + extra_h,
    )
}

fn chart_on<'a, 'b>(
    root: &'a DrawingArea<SVGBackend<'b>, plotters::coord::Shift>,
    title: &str,
    title_size: u32,
    xr: (f64, f64),
    zr: (f64, f64),
    axes: Option<(&str, &str)>,
) -> Result<Chart<'a, 'b>> {
    let mut b = ChartBuilder::on(root);
    b.caption(title, (FONT, title_size).into_font().style(FontStyle::Bold))
        .margin(14);
    if axes.is_some() {
        b.x_label_area_size(46).y_label_area_size(60);
    }
    let mut chart = b.build_cartesian_2d(xr.0..xr.1, zr.0..zr.1).map_err(pe)?;
    if let Some((xl, zl)) = axes {
        let fmt = |v: &f64| crate::render::plots::tick(*v);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(xl)
            .y_desc(zl)
            .axis_desc_style((FONT, 15))
            .label_style((FONT, 13))
            .x_label_formatter(&fmt)
            .y_label_formatter(&fmt)
            .draw()
            .map_err(pe)?;
    }
    Ok(chart)
}

fn polygon(
    chart: &mut Chart<'_, '_>,
    pts: Vec<(f64, f64)>,
    fill: RGBColor,
    line: RGBColor,
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Polygon::new(pts.clone(), fill.filled())))
        .map_err(pe)?;
    chart
        .draw_series(std::iter::once(PathElement::new(pts, line.stroke_width(2))))
        .map_err(pe)?;
    Ok(())
}

fn dashed(chart: &mut Chart<'_, '_>, pts: Vec<(f64, f64)>, line: RGBColor, w: u32) -> Result<()> {
    chart
        .draw_series(std::iter::once(DashedPathElement::new(
            pts,
            5,
            4,
            line.stroke_width(w),
        )))
        .map_err(pe)?;
    Ok(())
}

fn label(
    chart: &mut Chart<'_, '_>,
    s: &str,
    at: (f64, f64),
    style: &TextStyle<'static>,
) -> Result<()> {
    chart
        .draw_series(std::iter::once(Text::new(s.to_string(), at, style.clone())))
        .map_err(pe)?;
    Ok(())
}

fn cg_mark(chart: &mut Chart<'_, '_>, at: (f64, f64), r: f64) -> Result<()> {
    // The usual CG symbol: a circle with two opposite quadrants filled.
    polygon(chart, circle(at.0, at.1, r), WHITE, palette::INK)?;
    for q in [0.0, std::f64::consts::PI] {
        let mut pts = vec![at];
        for k in 0..=8 {
            let a = q + std::f64::consts::FRAC_PI_2 * k as f64 / 8.0;
            pts.push((at.0 + r * a.cos(), at.1 + r * a.sin()));
        }
        chart
            .draw_series(std::iter::once(Polygon::new(pts, palette::INK.filled())))
            .map_err(pe)?;
    }
    Ok(())
}

/// The closed outline of the seat's square, half-size `h`, centred at `at`.
fn seat_square((x, z): (f64, f64), h: f64) -> Vec<(f64, f64)> {
    vec![
        (x - h, z - h),
        (x + h, z - h),
        (x + h, z + h),
        (x - h, z + h),
        (x - h, z - h),
    ]
}

/// The seat's rest position: its outline dashed in the ghost colour.
fn seat_rest(chart: &mut Chart<'_, '_>, at: (f64, f64), h: f64) -> Result<()> {
    dashed(chart, seat_square(at, h), palette::GHOST, 2)
}

fn seat_mark(chart: &mut Chart<'_, '_>, at: (f64, f64), h: f64) -> Result<()> {
    polygon(chart, seat_square(at, h), palette::SEAT, palette::INK)
}

/// Side view (from the left) of the station layout.
///
/// # Errors
/// When plotters fails to draw.
pub fn side_view(v: &Vehicle) -> Result<String> {
    let (xr, xf) = hull_x(v);
    let x_range = (xr - 0.3, xf + 0.3);
    let z_range = (-0.35, HULL_TOP + 0.35);
    let size = equal_aspect_size(x_range.1 - x_range.0, z_range.1 - z_range.0, 80.0, true);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut c = chart_on(
            &root,
            "Side view from the left (schematic heights)",
            18,
            x_range,
            z_range,
            Some(("x, forward of the hull CG [m]", "height [m, schematic]")),
        )?;
        // Ground.
        c.draw_series(std::iter::once(PathElement::new(
            vec![(x_range.0, 0.0), (x_range.1, 0.0)],
            palette::GHOST.stroke_width(2),
        )))
        .map_err(pe)?;
        polygon(&mut c, hull_side(v), palette::HULL, palette::INK)?;
        let right_style = text_style(13, palette::RIGHT, HPos::Center, VPos::Top);
        let left_style = text_style(13, palette::LEFT, HPos::Center, VPos::Bottom);
        for s in v.side_stations(Side::Right) {
            dashed(
                &mut c,
                circle(s.x_m.value, WHEEL_R, WHEEL_R),
                palette::RIGHT,
                2,
            )?;
            label(&mut c, &s.name, (s.x_m.value, -0.05), &right_style)?;
        }
        for s in v.side_stations(Side::Left) {
            let x = s.x_m.value;
            polygon(
                &mut c,
                circle(x, WHEEL_R, WHEEL_R),
                RGBColor(0xe8, 0xea, 0xf6),
                palette::LEFT,
            )?;
            polygon(
                &mut c,
                circle(x, WHEEL_R, 0.05),
                palette::LEFT,
                palette::LEFT,
            )?;
            // The arm pivot on the hull, where the paper's accelerometer sat.
            c.draw_series(std::iter::once(PathElement::new(
                vec![(x, WHEEL_R), (x + 0.22, HULL_BOTTOM + 0.05)],
                palette::LEFT.stroke_width(3),
            )))
            .map_err(pe)?;
            label(&mut c, &s.name, (x, 2.0 * WHEEL_R + 0.04), &left_style)?;
        }
        cg_mark(&mut c, (0.0, CG_Z), 0.09)?;
        label(
            &mut c,
            "hull CG",
            (0.14, CG_Z),
            &text_style(14, palette::INK, HPos::Left, VPos::Center),
        )?;
        seat_mark(&mut c, (v.seat.x_m.value, SEAT_Z), 0.08)?;
        label(
            &mut c,
            "seat",
            (v.seat.x_m.value, SEAT_Z + 0.12),
            &text_style(14, palette::INK, HPos::Center, VPos::Bottom),
        )?;
        for s in &v.sensors {
            let (x, z) = (s.x_m.value, HULL_TOP - 0.15);
            polygon(
                &mut c,
                vec![
                    (x, z - 0.07),
                    (x + 0.07, z),
                    (x, z + 0.07),
                    (x - 0.07, z),
                    (x, z - 0.07),
                ],
                palette::MARK,
                palette::MARK,
            )?;
            label(
                &mut c,
                &s.name,
                (x + 0.1, z),
                &text_style(12, palette::MARK, HPos::Left, VPos::Center),
            )?;
        }
        label(
            &mut c,
            "front →",
            (xf + 0.2, HULL_TOP + 0.2),
            &text_style(14, palette::INK, HPos::Right, VPos::Center),
        )?;
        root.present().map_err(pe)?;
    }
    Ok(tag_svg(
        svg,
        "plot-layout-side",
        "station layout, side view",
    ))
}

/// Top view of the station layout.
///
/// # Errors
/// When plotters fails to draw.
pub fn top_view(v: &Vehicle) -> Result<String> {
    let (xr, xf) = hull_x(v);
    let w = hull_half_width(v);
    let x_range = (xr - 0.3, xf + 0.3);
    let y_range = (-w - 0.45, w + 0.45);
    let size = equal_aspect_size(x_range.1 - x_range.0, y_range.1 - y_range.0, 80.0, true);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut c = chart_on(
            &root,
            "Top view: stations, CG, seat, sensors",
            18,
            x_range,
            y_range,
            Some(("x, forward of the hull CG [m]", "y, left of the CG [m]")),
        )?;
        polygon(
            &mut c,
            vec![
                (xr, -w),
                (xf - 0.4, -w),
                (xf, -w + 0.3),
                (xf, w - 0.3),
                (xf - 0.4, w),
                (xr, w),
                (xr, -w),
            ],
            palette::HULL,
            palette::INK,
        )?;
        for side in [Side::Left, Side::Right] {
            let st: Vec<_> = v.side_stations(side).collect();
            if st.is_empty() {
                continue;
            }
            let col = if side == Side::Left {
                palette::LEFT
            } else {
                palette::RIGHT
            };
            let y_mean = st.iter().map(|s| s.y_m.value).sum::<f64>() / st.len() as f64;
            let x_lo = st.iter().fold(f64::INFINITY, |m, s| m.min(s.x_m.value)) - 0.45;
            let x_hi = st.iter().fold(f64::NEG_INFINITY, |m, s| m.max(s.x_m.value)) + 0.45;
            // Track band.
            polygon(
                &mut c,
                vec![
                    (x_lo, y_mean - 0.19),
                    (x_hi, y_mean - 0.19),
                    (x_hi, y_mean + 0.19),
                    (x_lo, y_mean + 0.19),
                    (x_lo, y_mean - 0.19),
                ],
                RGBColor(0xd0, 0xd4, 0xdb),
                palette::GHOST,
            )?;
            let (vp, dy) = if side == Side::Left {
                (VPos::Bottom, 0.24)
            } else {
                (VPos::Top, -0.24)
            };
            let ts = text_style(13, col, HPos::Center, vp);
            for s in st {
                let (x, y) = (s.x_m.value, s.y_m.value);
                polygon(
                    &mut c,
                    vec![
                        (x - WHEEL_R, y - 0.13),
                        (x + WHEEL_R, y - 0.13),
                        (x + WHEEL_R, y + 0.13),
                        (x - WHEEL_R, y + 0.13),
                        (x - WHEEL_R, y - 0.13),
                    ],
                    col,
                    col,
                )?;
                label(&mut c, &s.name, (x, y + dy), &ts)?;
            }
        }
        cg_mark(&mut c, (0.0, 0.0), 0.09)?;
        label(
            &mut c,
            "hull CG",
            (0.14, 0.0),
            &text_style(14, palette::INK, HPos::Left, VPos::Center),
        )?;
        let (sx, sy) = (v.seat.x_m.value, v.seat.y_m.value);
        seat_mark(&mut c, (sx, sy), 0.08)?;
        label(
            &mut c,
            "seat",
            (sx, sy - 0.12),
            &text_style(14, palette::INK, HPos::Center, VPos::Top),
        )?;
        for s in &v.sensors {
            let (x, y) = (s.x_m.value, s.y_m.value);
            polygon(
                &mut c,
                vec![
                    (x, y - 0.07),
                    (x + 0.07, y),
                    (x, y + 0.07),
                    (x - 0.07, y),
                    (x, y - 0.07),
                ],
                palette::MARK,
                palette::MARK,
            )?;
            label(
                &mut c,
                &s.name,
                (x, y + 0.1),
                &text_style(12, palette::MARK, HPos::Center, VPos::Bottom),
            )?;
        }
        label(
            &mut c,
            "front →",
            (xf + 0.2, w + 0.3),
            &text_style(14, palette::INK, HPos::Right, VPos::Center),
        )?;
        root.present().map_err(pe)?;
    }
    Ok(tag_svg(svg, "plot-layout-top", "station layout, top view"))
}

/// Whether a mode is drawn in rear view (roll-dominated) or side view.
pub fn is_roll_mode(m: &UndampedMode) -> bool {
    m.dominant_dof == Dof::HULL_ROLL
}

/// A mode shape: side view (hull bounce and pitch, seat, wheels of both
/// sides) or, for a roll mode, rear view. Displacements are scaled so the
/// largest drawn one is 0.35 m.
///
/// # Errors
/// When plotters fails to draw.
pub fn mode_shape(v: &Vehicle, k: usize, m: &UndampedMode) -> Result<String> {
    let title = format!("Mode {} · {} · {:.3} Hz", k + 1, m.name, m.frequency_hz);
    let id = format!("plot-mode-{}", k + 1);
    let svg = if is_roll_mode(m) {
        rear_view_mode(v, &m.shape, &title)?
    } else {
        side_view_mode(v, &m.shape, &title)?
    };
    Ok(tag_svg(svg, &id, &title))
}

/// A roll mode from the rear: the hull's roll about its bounce, the mean
/// wheel displacement of each side, the seat; untagged SVG.
fn rear_view_mode(v: &Vehicle, phi: &[f64], title: &str) -> Result<String> {
    let zh = phi[Dof::HULL_BOUNCE.index()];
    let ph = phi[Dof::HULL_ROLL.index()];
    let zs = phi[Dof::SEAT_BOUNCE.index()];
    let mut svg = String::new();
    // Rear view: horizontal coordinate h = −y (the vehicle's left on the left).
    let w = hull_half_width(v);
    let u = |y: f64| zh + y * ph;
    let mean_wheel = |side: Side| {
        let (mut sum, mut n) = (0.0, 0);
        for (i, s) in v.stations.iter().enumerate() {
            if s.side == side {
                sum += phi[Dof::wheel(i).index()];
                n += 1;
            }
        }
        if n > 0 { sum / n as f64 } else { 0.0 }
    };
    let zl = mean_wheel(Side::Left);
    let zr = mean_wheel(Side::Right);
    let b = v
        .stations
        .iter()
        .fold(0.0f64, |a, s| a.max(s.y_m.value.abs()));
    let peak = [u(w), u(-w), zl, zr, zs]
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    let s = if peak > 0.0 { 0.35 / peak } else { 0.0 };
    let h_range = (-w - 0.5, w + 0.5);
    let z_range = (-0.3, HULL_TOP + 0.6);
    let size = equal_aspect_size(h_range.1 - h_range.0, z_range.1 - z_range.0, 56.0, false);
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut c = chart_on(&root, title, 15, h_range, z_range, None)?;
        c.draw_series(std::iter::once(PathElement::new(
            vec![(h_range.0, 0.0), (h_range.1, 0.0)],
            palette::GHOST.stroke_width(2),
        )))
        .map_err(pe)?;
        let corners = [
            (w, HULL_BOTTOM),
            (-w, HULL_BOTTOM),
            (-w, HULL_TOP),
            (w, HULL_TOP),
            (w, HULL_BOTTOM),
        ];
        let ghost: Vec<(f64, f64)> = corners.iter().map(|&(y, z)| (-y, z)).collect();
        let moved: Vec<(f64, f64)> = corners.iter().map(|&(y, z)| (-y, z + s * u(y))).collect();
        dashed(&mut c, ghost, palette::GHOST, 2)?;
        polygon(&mut c, moved, palette::HULL, palette::INK)?;
        for (y, zw, col) in [(b, zl, palette::LEFT), (-b, zr, palette::RIGHT)] {
            dashed(&mut c, circle(-y, WHEEL_R, WHEEL_R), palette::GHOST, 1)?;
            polygon(
                &mut c,
                circle(-y, WHEEL_R + s * zw, WHEEL_R),
                RGBColor(0xe8, 0xea, 0xf6),
                col,
            )?;
        }
        cg_mark(&mut c, (0.0, CG_Z + s * zh), 0.08)?;
        let sy = v.seat.y_m.value;
        seat_rest(&mut c, (-sy, SEAT_Z), 0.08)?;
        seat_mark(&mut c, (-sy, SEAT_Z + s * zs), 0.08)?;
        label(
            &mut c,
            "left",
            (-w, HULL_TOP + 0.45),
            &text_style(13, palette::LEFT, HPos::Left, VPos::Center),
        )?;
        label(
            &mut c,
            "right",
            (w, HULL_TOP + 0.45),
            &text_style(13, palette::RIGHT, HPos::Right, VPos::Center),
        )?;
        label(
            &mut c,
            "rear view",
            (0.0, HULL_TOP + 0.45),
            &text_style(13, palette::INK, HPos::Center, VPos::Center),
        )?;
        root.present().map_err(pe)?;
    }
    Ok(svg)
}

/// A bounce/pitch/wheel mode from the left side: the hull's bounce and pitch,
/// every wheel (right ones dashed), the seat; untagged SVG.
fn side_view_mode(v: &Vehicle, phi: &[f64], title: &str) -> Result<String> {
    let zh = phi[Dof::HULL_BOUNCE.index()];
    let th = phi[Dof::HULL_PITCH.index()];
    let zs = phi[Dof::SEAT_BOUNCE.index()];
    let mut svg = String::new();
    let (xr, xf) = hull_x(v);
    let u = |x: f64| zh + x * th;
    let mut peak = [u(xr), u(xf), zs]
        .iter()
        .fold(0.0f64, |a, x| a.max(x.abs()));
    for i in 0..v.stations.len() {
        peak = peak.max(phi[Dof::wheel(i).index()].abs());
    }
    let s = if peak > 0.0 { 0.35 / peak } else { 0.0 };
    let x_range = (xr - 0.3, xf + 0.3);
    let z_range = (-0.3, HULL_TOP + 0.6);
    let size = equal_aspect_size(x_range.1 - x_range.0, z_range.1 - z_range.0, 56.0, false);
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE).map_err(pe)?;
        let mut c = chart_on(&root, title, 15, x_range, z_range, None)?;
        c.draw_series(std::iter::once(PathElement::new(
            vec![(x_range.0, 0.0), (x_range.1, 0.0)],
            palette::GHOST.stroke_width(2),
        )))
        .map_err(pe)?;
        let outline = hull_side(v);
        dashed(&mut c, outline.clone(), palette::GHOST, 2)?;
        let moved: Vec<(f64, f64)> = outline.iter().map(|&(x, z)| (x, z + s * u(x))).collect();
        polygon(&mut c, moved, palette::HULL, palette::INK)?;
        for (i, st) in v.stations.iter().enumerate() {
            let x = st.x_m.value;
            let zw = WHEEL_R + s * phi[Dof::wheel(i).index()];
            dashed(&mut c, circle(x, WHEEL_R, WHEEL_R), palette::GHOST, 1)?;
            if st.side == Side::Left {
                polygon(
                    &mut c,
                    circle(x, zw, WHEEL_R),
                    RGBColor(0xe8, 0xea, 0xf6),
                    palette::LEFT,
                )?;
            } else {
                dashed(&mut c, circle(x, zw, WHEEL_R), palette::RIGHT, 2)?;
            }
        }
        cg_mark(&mut c, (0.0, CG_Z + s * zh), 0.08)?;
        seat_rest(&mut c, (v.seat.x_m.value, SEAT_Z), 0.08)?;
        seat_mark(&mut c, (v.seat.x_m.value, SEAT_Z + s * zs), 0.08)?;
        label(
            &mut c,
            "front →   left wheels solid, right dashed",
            ((x_range.0 + x_range.1) / 2.0, HULL_TOP + 0.45),
            &text_style(13, palette::INK, HPos::Center, VPos::Center),
        )?;
        root.present().map_err(pe)?;
    }
    Ok(svg)
}

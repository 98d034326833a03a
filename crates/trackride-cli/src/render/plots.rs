//! SVG plots made with plotters into strings: line and scatter charts on
//! linear or log axes and grouped bar charts (with optional interval
//! whiskers), in the colours of [`super::Source`]. Parallel coordinates are
//! in [`super::parallel`].

use anyhow::{Result, anyhow};
use plotters::coord::combinators::{BindKeyPoints, LogCoord, WithKeyPoints};
use plotters::coord::ranged1d::{AsRangedCoord, DefaultFormatting, KeyPointHint, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use trackride::sim::ChannelKind;

use super::Source;
use super::escape;

/// Colours of things that are not sources.
pub mod palette {
    use plotters::style::RGBColor;
    /// Left track, left side (not a source colour).
    pub const LEFT: RGBColor = RGBColor(0x4a, 0x4f, 0x5a);
    /// Right track, right side (not a source colour).
    pub const RIGHT: RGBColor = RGBColor(0x17, 0xa5, 0xb8);
    /// A light tint of the linear colour, for a second linear series (right side).
    pub const LINEAR_LIGHT: RGBColor = RGBColor(0x9e, 0xc9, 0xe9);
    /// Outlines of drawings.
    pub const INK: RGBColor = RGBColor(0x1d, 0x23, 0x30);
    /// Undeformed shapes, light fills.
    pub const GHOST: RGBColor = RGBColor(0xa8, 0xb0, 0xbd);
    /// Hull fill.
    pub const HULL: RGBColor = RGBColor(0xdc, 0xe3, 0xd5);
    /// Seat fill.
    pub const SEAT: RGBColor = RGBColor(0xff, 0xe0, 0x8a);
    /// Excitation-frequency markers.
    pub const MARK: RGBColor = RGBColor(0xc0, 0x1c, 0x28);
}

/// One curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Dashed line.
    pub dashed: bool,
    /// Stroke width, px.
    pub width: u32,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

impl Series {
    /// A curve in the colour and dash of `source`, labelled with its name.
    pub fn of(source: Source, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: source.label().into(),
            color: source.color(),
            dashed: source.dashed(),
            width: 2,
            points,
        }
    }

    /// A curve with its own label and colour.
    pub fn new(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            color,
            dashed: false,
            width: 2,
            points,
        }
    }

    /// Dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// With another stroke width.
    pub fn width(mut self, w: u32) -> Self {
        self.width = w;
        self
    }

    /// With another label.
    pub fn label(mut self, l: impl Into<String>) -> Self {
        self.label = l.into();
        self
    }
}

/// A point marker with a legend entry.
#[derive(Clone, Debug)]
pub struct Marker {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Position.
    pub at: (f64, f64),
}

/// The mark of a scatter point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Filled circle.
    Dot,
    /// Hollow circle.
    Ring,
    /// Diagonal cross.
    Cross,
    /// Filled diamond with a white rim.
    Diamond,
    /// Hollow triangle pointing up (a value above the plotted range).
    ArrowUp,
    /// Hollow triangle pointing down (a value below the plotted range).
    ArrowDown,
}

/// A text label in data coordinates, drawn just above its point.
#[derive(Clone, Debug)]
pub struct TextLabel {
    /// Position (x, y) of the point it labels.
    pub at: (f64, f64),
    /// Text.
    pub text: String,
    /// Colour.
    pub color: RGBColor,
}

/// A set of scatter points in one mark and colour, with a legend entry.
#[derive(Clone, Debug)]
pub struct PointSet {
    /// Legend text (empty: no entry).
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Mark.
    pub shape: Shape,
    /// Radius of the mark, px.
    pub radius: u32,
    /// Points (x, y); non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
}

impl PointSet {
    /// Points of radius 3.
    pub fn new(
        label: impl Into<String>,
        color: RGBColor,
        shape: Shape,
        points: Vec<(f64, f64)>,
    ) -> Self {
        Self {
            label: label.into(),
            color,
            shape,
            radius: 3,
            points,
        }
    }

    /// With another radius.
    pub fn radius(mut self, r: u32) -> Self {
        self.radius = r;
        self
    }
}

/// A vertical line across the plot, with a legend entry.
#[derive(Clone, Debug)]
pub struct VLine {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Position on x.
    pub x: f64,
}

/// A horizontal line across the plot, with a legend entry.
#[derive(Clone, Debug)]
pub struct HLine {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Position on y.
    pub y: f64,
    /// Dashed.
    pub dashed: bool,
}

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (positive values only).
    Log,
}

/// A line chart.
pub struct XyPlot {
    /// SVG element id (unique in the report).
    pub id: String,
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// x scale.
    pub x_scale: Scale,
    /// y scale.
    pub y_scale: Scale,
    /// x range; from the data when `None`.
    pub x_range: Option<(f64, f64)>,
    /// y range; from the data when `None`.
    pub y_range: Option<(f64, f64)>,
    /// Curves.
    pub series: Vec<Series>,
    /// Scatter points, drawn over the curves.
    pub points: Vec<PointSet>,
    /// Point markers.
    pub markers: Vec<Marker>,
    /// Vertical lines.
    pub vlines: Vec<VLine>,
    /// Horizontal lines.
    pub hlines: Vec<HLine>,
    /// Text labels beside points.
    pub labels: Vec<TextLabel>,
    /// Size of the chart, px; the legend strip below it adds to the height.
    pub size: (u32, u32),
    /// Small multiple: smaller fonts, margins and fewer ticks.
    pub compact: bool,
    /// The y-axis ticks of a linear y axis, when the automatic ones will not
    /// do (a phase axis ticks at multiples of 90°: [`PHASE_TICKS_DEG`]).
    pub y_ticks: Option<Vec<f64>>,
}

/// Ticks of a phase axis over ±180°, deg.
pub const PHASE_TICKS_DEG: [f64; 5] = [-180.0, -90.0, 0.0, 90.0, 180.0];

impl XyPlot {
    /// A linear–linear plot of the default size with no curves yet.
    pub fn new(id: &str, title: &str, x_label: &str, y_label: &str) -> Self {
        Self {
            id: id.into(),
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            x_range: None,
            y_range: None,
            series: Vec::new(),
            points: Vec::new(),
            markers: Vec::new(),
            vlines: Vec::new(),
            hlines: Vec::new(),
            labels: Vec::new(),
            size: (620, 360),
            compact: false,
            y_ticks: None,
        }
    }

    /// Make the y axis a phase axis: −180° to 180°, ticked every 90°.
    pub fn phase_y_axis(&mut self) {
        self.y_range = Some((-180.0, 180.0));
        self.y_ticks = Some(PHASE_TICKS_DEG.to_vec());
    }

    /// Fix the x range to the data's, widened by 4 % on each side (a linear
    /// x axis), so that marks at the ends are drawn whole.
    pub fn pad_x(&mut self) {
        if self.x_scale == Scale::Linear {
            let (lo, hi) = data_range(self, true, Scale::Linear);
            let pad = 0.04 * (hi - lo);
            self.x_range = Some((lo - pad, hi + pad));
        }
    }

    /// Render to SVG markup.
    ///
    /// # Errors
    /// When plotters fails to draw (it does not for valid ranges).
    pub fn render(&self) -> Result<String> {
        self.render_above(None)
    }

    /// Render this plot with `below` under it in one SVG (a Bode plot's
    /// magnitude over its phase), sharing the legend strip: this plot's
    /// entries, then those of `below` not already in it.
    ///
    /// # Errors
    /// When plotters fails to draw.
    pub fn render_over(&self, below: &XyPlot) -> Result<String> {
        self.render_above(Some(below))
    }

    fn render_above(&self, below: Option<&XyPlot>) -> Result<String> {
        let mut entries = self.legend_entries();
        if let Some(b) = below {
            for e in b.legend_entries() {
                if !entries.iter().any(|o| o.label == e.label) {
                    entries.push(e);
                }
            }
        }
        let rows = legend_rows(&entries, self.size.0);
        let strip = if rows.is_empty() {
            0
        } else {
            LEGEND_ROW_PX * rows.len() as u32 + 10
        };
        let h_below = below.map_or(0, |b| b.size.1);
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (self.size.0, self.size.1 + h_below + strip))
                    .into_drawing_area();
            root.fill(&WHITE).map_err(pe)?;
            let (upper, rest) = root.split_vertically(self.size.1);
            self.draw_on(&upper)?;
            let lower = match below {
                Some(b) => {
                    let (middle, lower) = rest.split_vertically(h_below);
                    b.draw_on(&middle)?;
                    lower
                }
                None => rest,
            };
            draw_legend(&lower, &entries, &rows)?;
            root.present().map_err(pe)?;
        }
        Ok(tag_svg(svg, &self.id, &self.title))
    }

    /// Draw the chart (no legend) on `area`, on this plot's scales.
    fn draw_on(&self, area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>) -> Result<()> {
        let xr = self
            .x_range
            .unwrap_or_else(|| data_range(self, true, self.x_scale));
        let yr = self
            .y_range
            .unwrap_or_else(|| data_range(self, false, self.y_scale));
        match (self.x_scale, self.y_scale, &self.y_ticks) {
            (Scale::Linear, Scale::Linear, Some(t)) => {
                draw_xy(self, area, xr.0..xr.1, TickedAxis::new(yr, t))
            }
            (Scale::Log, Scale::Linear, Some(t)) => {
                draw_xy(self, area, log_axis(xr), TickedAxis::new(yr, t))
            }
            (_, Scale::Log, Some(_)) => {
                anyhow::bail!("plot {}: fixed ticks need a linear y axis", self.id)
            }
            (Scale::Linear, Scale::Linear, None) => draw_xy(self, area, xr.0..xr.1, yr.0..yr.1),
            (Scale::Linear, Scale::Log, None) => draw_xy(self, area, xr.0..xr.1, log_axis(yr)),
            (Scale::Log, Scale::Linear, None) => draw_xy(self, area, log_axis(xr), yr.0..yr.1),
            (Scale::Log, Scale::Log, None) => draw_xy(self, area, log_axis(xr), log_axis(yr)),
        }
    }

    /// Legend entries: series, point sets, lines, then markers (labelled
    /// ones only).
    fn legend_entries(&self) -> Vec<LegendEntry> {
        let mut out = Vec::new();
        for s in &self.series {
            out.push(LegendEntry {
                label: s.label.clone(),
                color: s.color,
                sample: if s.dashed {
                    Sample::Dashed
                } else {
                    Sample::Line
                },
            });
        }
        for s in &self.points {
            out.push(LegendEntry {
                label: s.label.clone(),
                color: s.color,
                sample: Sample::Mark(s.shape),
            });
        }
        for h in &self.hlines {
            out.push(LegendEntry {
                label: h.label.clone(),
                color: h.color,
                sample: if h.dashed {
                    Sample::Dashed
                } else {
                    Sample::Line
                },
            });
        }
        for v in &self.vlines {
            out.push(LegendEntry {
                label: v.label.clone(),
                color: v.color,
                sample: Sample::Dashed,
            });
        }
        for m in &self.markers {
            out.push(LegendEntry {
                label: m.label.clone(),
                color: m.color,
                sample: Sample::Dot,
            });
        }
        out.retain(|e| !e.label.is_empty());
        out
    }
}

/// What a legend entry shows beside its text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Sample {
    /// A line.
    Line,
    /// A dashed line.
    Dashed,
    /// A marker dot.
    Dot,
    /// A scatter mark.
    Mark(Shape),
    /// A filled box (a bar).
    Bar,
}

/// One legend entry.
#[derive(Clone, Debug)]
pub(super) struct LegendEntry {
    /// Text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Sample beside the text.
    pub sample: Sample,
}

/// Height of one legend row, px.
pub(super) const LEGEND_ROW_PX: u32 = 22;
/// Estimated width of a legend character at the legend font size, px
/// (the SVG has no font metrics; generous for a sans-serif at 14 px).
const LEGEND_CHAR_PX: f64 = 7.4;

fn entry_width(e: &LegendEntry) -> u32 {
    34 + (e.label.chars().count() as f64 * LEGEND_CHAR_PX).ceil() as u32 + 22
}

/// Entries laid out in rows that fit `width`: indices per row.
pub(super) fn legend_rows(entries: &[LegendEntry], width: u32) -> Vec<Vec<usize>> {
    let avail = width.saturating_sub(2 * 16);
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0;
    for (i, e) in entries.iter().enumerate() {
        let w = entry_width(e);
        if rows.is_empty() || used + w > avail {
            rows.push(Vec::new());
            used = 0;
        }
        rows.last_mut().expect("a row").push(i);
        used += w;
    }
    rows
}

/// Draw the legend in the strip below the chart.
pub(super) fn draw_legend(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    entries: &[LegendEntry],
    rows: &[Vec<usize>],
) -> Result<()> {
    let style =
        TextStyle::from((FONT, 14).into_font()).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Left,
            plotters::style::text_anchor::VPos::Center,
        ));
    for (r, row) in rows.iter().enumerate() {
        let y = 6 + (LEGEND_ROW_PX * r as u32 + LEGEND_ROW_PX / 2) as i32;
        let mut x = 16i32;
        for &i in row {
            let e = &entries[i];
            let st = e.color.stroke_width(3);
            match e.sample {
                Sample::Line => area
                    .draw(&PathElement::new(vec![(x, y), (x + 26, y)], st))
                    .map_err(pe)?,
                Sample::Dashed => area
                    .draw(&DashedPathElement::new(vec![(x, y), (x + 26, y)], 6, 4, st))
                    .map_err(pe)?,
                Sample::Dot => area
                    .draw(&Circle::new((x + 13, y), 5, e.color.filled()))
                    .map_err(pe)?,
                Sample::Mark(shape) => draw_marks(area, &[(x + 13, y)], shape, 5, e.color)?,
                Sample::Bar => area
                    .draw(&Rectangle::new(
                        [(x + 4, y - 7), (x + 22, y + 7)],
                        e.color.filled(),
                    ))
                    .map_err(pe)?,
            }
            area.draw(&Text::new(e.label.clone(), (x + 34, y), style.clone()))
                .map_err(pe)?;
            x += entry_width(e) as i32;
        }
    }
    Ok(())
}

/// Draw scatter marks at `pts` (in the area's coordinates): `shape` of
/// A horizontal line `h` from `from` to `to` (plot coordinates), solid or
/// dashed, 2 px.
fn draw_hline<DB, CT>(
    area: &DrawingArea<DB, CT>,
    from: CT::From,
    to: CT::From,
    h: &HLine,
) -> Result<()>
where
    DB: DrawingBackend,
    CT: plotters::coord::CoordTranslate,
    CT::From: Clone,
{
    let style = h.color.stroke_width(2);
    let pts = vec![from, to];
    if h.dashed {
        area.draw(&DashedPathElement::new(pts, 8, 5, style))
            .map_err(pe)
    } else {
        area.draw(&PathElement::new(pts, style)).map_err(pe)
    }
}

/// radius `r` px in `color`.
pub fn draw_marks<DB, CT>(
    area: &DrawingArea<DB, CT>,
    pts: &[CT::From],
    shape: Shape,
    r: u32,
    color: RGBColor,
) -> Result<()>
where
    DB: DrawingBackend,
    CT: plotters::coord::CoordTranslate,
    CT::From: Clone,
{
    let ri = r as i32;
    for at in pts {
        let at = at.clone();
        match shape {
            Shape::Dot => {
                area.draw(&(EmptyElement::at(at) + Circle::new((0, 0), r, color.filled())))
            }
            Shape::Ring => {
                area.draw(&(EmptyElement::at(at) + Circle::new((0, 0), r, color.stroke_width(2))))
            }
            Shape::Cross => {
                area.draw(&(EmptyElement::at(at) + Cross::new((0, 0), r, color.stroke_width(2))))
            }
            Shape::ArrowUp | Shape::ArrowDown => {
                let d = ri + 2;
                let s = if shape == Shape::ArrowUp { -1 } else { 1 };
                let tri = vec![(0, s * d), (d, -s * d / 2), (-d, -s * d / 2), (0, s * d)];
                area.draw(
                    &(EmptyElement::at(at)
                        + Polygon::new(tri[..3].to_vec(), WHITE.filled())
                        + PathElement::new(tri, color.stroke_width(2))),
                )
            }
            Shape::Diamond => {
                let d = ri + 1;
                let rim = vec![(0, -d), (d, 0), (0, d), (-d, 0), (0, -d)];
                area.draw(
                    &(EmptyElement::at(at)
                        + Polygon::new(rim[..4].to_vec(), color.filled())
                        + PathElement::new(rim, WHITE.stroke_width(1))),
                )
            }
        }
        .map_err(pe)?;
    }
    Ok(())
}

/// Plotters' errors carry the backend's error type; keep the message.
pub fn pe<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plot: {e:?}")
}

/// Give the plot's `<svg>` an id, a class and an accessible name.
pub fn tag_svg(svg: String, id: &str, title: &str) -> String {
    let attrs = format!(
        "<svg id=\"{}\" class=\"plot\" role=\"img\" aria-label=\"{}\" ",
        escape(id),
        escape(title)
    );
    match svg.find("<svg ") {
        Some(p) => {
            let mut out = String::with_capacity(svg.len() + attrs.len());
            out.push_str(&svg[..p]);
            out.push_str(&attrs);
            out.push_str(&svg[p + 5..]);
            out
        }
        None => svg,
    }
}

/// Range of the data on one axis, padded; positive values only on a log axis.
fn data_range(p: &XyPlot, x: bool, scale: Scale) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut take = |v: f64| {
        if v.is_finite() && (scale == Scale::Linear || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    };
    for s in &p.series {
        for &(a, b) in &s.points {
            take(if x { a } else { b });
        }
    }
    for s in &p.points {
        for &(a, b) in &s.points {
            take(if x { a } else { b });
        }
    }
    for m in &p.markers {
        take(if x { m.at.0 } else { m.at.1 });
    }
    if x {
        p.vlines.iter().for_each(|l| take(l.x));
    } else {
        p.hlines.iter().for_each(|l| take(l.y));
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return if scale == Scale::Log {
            (0.1, 10.0)
        } else {
            (0.0, 1.0)
        };
    }
    match scale {
        Scale::Linear => {
            if hi - lo < 1e-12 * (1.0 + hi.abs()) {
                let d = if hi == 0.0 { 1.0 } else { 0.1 * hi.abs() };
                return (lo - d, hi + d);
            }
            if x {
                (lo, hi)
            } else {
                let pad = 0.06 * (hi - lo);
                (lo - pad, hi + pad)
            }
        }
        Scale::Log => {
            if hi / lo < 1.0 + 1e-9 {
                return (lo / 2.0, hi * 2.0);
            }
            if x {
                (lo, hi)
            } else {
                let f = (hi / lo).powf(0.05);
                (lo / f, hi * f)
            }
        }
    }
}

/// Tick label: a few significant figures, no trailing zeros.
pub fn tick(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    let s = if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else if a >= 1.0 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    };
    if s.contains('.') && !s.contains('e') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The tick labels of one axis: on a linear axis [`tick`]; on a log axis
/// all in one notation (`1e-5` style when any label would need it, plain
/// otherwise), at the key points of [`log_key_points`].
#[derive(Clone, Copy, Debug)]
struct AxisLabels {
    log: bool,
    /// Exponent notation for every label.
    exponent: bool,
    /// Width of the axis range (a key point within 1e-9 of it of zero is 0).
    span: f64,
}

impl AxisLabels {
    fn new(scale: Scale, range: (f64, f64)) -> Self {
        let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
        let log = scale == Scale::Log && lo > 0.0;
        Self {
            log,
            exponent: log && (lo < 1e-3 || hi >= 1e5),
            span: hi - lo,
        }
    }

    fn label(&self, v: f64) -> String {
        if !self.log {
            // Round-off of a key point at zero (−3e-17) is zero.
            return tick(if v.abs() < 1e-9 * self.span { 0.0 } else { v });
        }
        if v.is_nan() || v <= 0.0 {
            return String::new();
        }
        if self.exponent {
            let mut e = v.log10().floor();
            let mut m = (v / 10f64.powf(e)).round();
            if m >= 10.0 {
                m = 1.0;
                e += 1.0;
            }
            format!("{m:.0}e{e:.0}")
        } else {
            tick(v)
        }
    }
}

/// Labelled and grid points of a log axis over `range`: every 1–9 multiple
/// of a decade when it spans at most one decade, 1, 2 and 5 times the
/// decades up to three, the decades beyond (every other one past eight);
/// grid lines at every 1–9 multiple up to six decades, at the decades
/// beyond. The labelled points are never empty for a valid range.
fn log_key_points(range: (f64, f64)) -> (Vec<f64>, Vec<f64>) {
    let (lo, hi) = (range.0.min(range.1), range.0.max(range.1));
    if !(lo > 0.0 && hi.is_finite()) {
        return (Vec::new(), Vec::new());
    }
    let decades = (hi / lo).log10();
    let mantissas: &[f64] = if decades <= 1.0 {
        &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]
    } else if decades <= 3.0 {
        &[1.0, 2.0, 5.0]
    } else {
        &[1.0]
    };
    let step = if decades > 8.0 { 2 } else { 1 };
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let mut bold = Vec::new();
    let mut light = Vec::new();
    for e in e0..=e1 {
        let d = 10f64.powi(e);
        for m in 1..=9 {
            let v = m as f64 * d;
            if inside(v) && (decades <= 6.0 || m == 1) {
                light.push(v);
            }
        }
        if (e - e0) % step == 0 {
            for &m in mantissas {
                let v = m * d;
                if inside(v) {
                    bold.push(v);
                }
            }
        }
    }
    if bold.is_empty() {
        bold.push(lo);
        bold.push(hi);
    }
    (bold, light)
}

/// A log axis over `r` with the key points of [`log_key_points`].
fn log_axis(r: (f64, f64)) -> WithKeyPoints<LogCoord<f64>> {
    let (bold, light) = log_key_points(r);
    (r.0..r.1)
        .log_scale()
        .with_key_points(bold)
        .with_light_points(light)
}

/// The parts of a polyline inside the box `x` × `y` (each `(lo, hi)`),
/// the crossings of its edges interpolated (in log coordinates on a log
/// axis), so a curve that leaves the plot is cut at the edge instead of
/// being drawn along it. A non-finite point (or a non-positive one on a log
/// axis) breaks the line too.
pub fn clip_polyline(
    pts: &[(f64, f64)],
    x: (f64, f64),
    y: (f64, f64),
    x_log: bool,
    y_log: bool,
) -> Vec<Vec<(f64, f64)>> {
    let fwd = |v: f64, log: bool| {
        if !log {
            v
        } else if v > 0.0 {
            v.ln()
        } else {
            f64::NAN
        }
    };
    let back = |v: f64, log: bool| if log { v.exp() } else { v };
    let bu = (fwd(x.0, x_log), fwd(x.1, x_log));
    let bv = (fwd(y.0, y_log), fwd(y.1, y_log));
    let inside = |p: (f64, f64)| p.0 >= bu.0 && p.0 <= bu.1 && p.1 >= bv.0 && p.1 <= bv.1;
    let lerp =
        |a: (f64, f64), b: (f64, f64), t: f64| (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for &(a, b) in pts {
        let p = (fwd(a, x_log), fwd(b, y_log));
        if !(p.0.is_finite() && p.1.is_finite()) {
            runs.push(std::mem::take(&mut cur));
            prev = None;
            continue;
        }
        match prev {
            None => {
                if inside(p) {
                    cur.push(p);
                }
            }
            Some(q) => match clip_segment(q, p, bu, bv) {
                Some((t0, t1)) => {
                    if t0 > 0.0 || cur.is_empty() {
                        runs.push(std::mem::take(&mut cur));
                        cur.push(lerp(q, p, t0));
                    }
                    cur.push(lerp(q, p, t1));
                    if t1 < 1.0 {
                        runs.push(std::mem::take(&mut cur));
                    }
                }
                None => runs.push(std::mem::take(&mut cur)),
            },
        }
        prev = Some(p);
    }
    runs.push(cur);
    runs.into_iter()
        .filter(|r| r.len() >= 2)
        .map(|r| {
            r.into_iter()
                .map(|(u, v)| (back(u, x_log), back(v, y_log)))
                .collect()
        })
        .collect()
}

/// Liang–Barsky: the parameters `t0 ≤ t1` in [0, 1] of the part of the
/// segment `p + t (q − p)` inside the box `u` × `v`, or `None` when it
/// misses it.
fn clip_segment(p: (f64, f64), q: (f64, f64), u: (f64, f64), v: (f64, f64)) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [
        (-dx, p.0 - u.0),
        (dx, u.1 - p.0),
        (-dy, p.1 - v.0),
        (dy, v.1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    Some((t0, t1))
}

/// A linear axis ticked at given values (plotters' own `with_key_points`
/// loses the default value formatting the mesh needs).
struct TickedAxis {
    inner: RangedCoordf64,
    ticks: Vec<f64>,
}

impl TickedAxis {
    fn new((lo, hi): (f64, f64), ticks: &[f64]) -> Self {
        Self {
            inner: (lo..hi).into(),
            ticks: ticks
                .iter()
                .copied()
                .filter(|t| (lo..=hi).contains(t))
                .collect(),
        }
    }
}

impl Ranged for TickedAxis {
    type ValueType = f64;
    type FormatOption = DefaultFormatting;

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        // The bold grid and the labels at the ticks; no light lines between.
        if hint.weight().allow_light_points() {
            Vec::new()
        } else {
            self.ticks.clone()
        }
    }
}

const FONT: &str = "sans-serif";

fn draw_xy<X, Y>(
    p: &XyPlot,
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    x: X,
    y: Y,
) -> Result<()>
where
    X: AsRangedCoord<Value = f64>,
    Y: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
    Y::CoordDescType: ValueFormatter<f64>,
{
    // (caption, margin, x label area, y label area, axis text, tick text, x ticks, y ticks)
    let (cap, margin, xa, ya, desc, lab, nx, ny) = if p.compact {
        (14, 8, 40, 62, 13, 11, 5, 5)
    } else {
        (19, 14, 52, 74, 16, 14, 9, 7)
    };
    let mut builder = ChartBuilder::on(root);
    if !p.title.is_empty() {
        builder.caption(&p.title, (FONT, cap).into_font().style(FontStyle::Bold));
    }
    let mut chart = builder
        .margin(margin)
        .margin_right(margin + 8)
        .x_label_area_size(xa)
        .y_label_area_size(ya)
        .build_cartesian_2d(x, y)
        .map_err(pe)?;
    let (x0, x1) = {
        let r = chart.x_range();
        (r.start, r.end)
    };
    let (y0, y1) = {
        let r = chart.y_range();
        (r.start, r.end)
    };
    let xl = AxisLabels::new(p.x_scale, (x0, x1));
    let yl = AxisLabels::new(p.y_scale, (y0, y1));
    let xfmt = |v: &f64| xl.label(*v);
    let yfmt = |v: &f64| yl.label(*v);
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .axis_desc_style((FONT, desc))
        .label_style((FONT, lab))
        .light_line_style(RGBColor(0xf0, 0xf2, 0xf5))
        .bold_line_style(RGBColor(0xdd, 0xe1, 0xe7))
        .x_label_formatter(&xfmt)
        .y_label_formatter(&yfmt)
        .x_labels(nx)
        .y_labels(ny)
        .draw()
        .map_err(pe)?;
    let (x_log, y_log) = (p.x_scale == Scale::Log, p.y_scale == Scale::Log);
    let (xlo, xhi) = (x0.min(x1), x0.max(x1));
    let (ylo, yhi) = (y0.min(y1), y0.max(y1));
    let in_x = |v: f64| v >= xlo && v <= xhi;
    let in_y = |v: f64| v >= ylo && v <= yhi;
    for h in p.hlines.iter().filter(|h| in_y(h.y)) {
        draw_hline(chart.plotting_area(), (x0, h.y), (x1, h.y), h)?;
    }
    for v in p.vlines.iter().filter(|v| in_x(v.x)) {
        chart
            .draw_series(std::iter::once(DashedPathElement::new(
                vec![(v.x, y0), (v.x, y1)],
                6,
                4,
                v.color.stroke_width(2),
            )))
            .map_err(pe)?;
    }
    for s in &p.series {
        let style = s.color.stroke_width(s.width);
        for run in clip_polyline(&s.points, (xlo, xhi), (ylo, yhi), x_log, y_log) {
            if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(run, 7, 4, style))
                    .map_err(pe)?;
            } else {
                chart.draw_series(LineSeries::new(run, style)).map_err(pe)?;
            }
        }
    }
    for s in &p.points {
        let shown = |&(a, b): &(f64, f64)| {
            a.is_finite()
                && b.is_finite()
                && (p.x_scale == Scale::Linear || a > 0.0)
                && (p.y_scale == Scale::Linear || b > 0.0)
                && in_x(a)
                && in_y(b)
        };
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(shown).collect();
        draw_marks(chart.plotting_area(), &pts, s.shape, s.radius, s.color)?;
    }
    let text =
        TextStyle::from((FONT, lab).into_font()).pos(plotters::style::text_anchor::Pos::new(
            plotters::style::text_anchor::HPos::Center,
            plotters::style::text_anchor::VPos::Bottom,
        ));
    for l in p.labels.iter().filter(|l| in_x(l.at.0) && in_y(l.at.1)) {
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(l.at)
                    + Text::new(l.text.clone(), (0, -10), text.clone().color(&l.color)),
            ))
            .map_err(pe)?;
    }
    for m in p.markers.iter().filter(|m| in_x(m.at.0) && in_y(m.at.1)) {
        chart
            .draw_series(std::iter::once(Circle::new(m.at, 6, m.color.filled())))
            .map_err(pe)?;
        chart
            .draw_series(std::iter::once(Circle::new(m.at, 6, WHITE.stroke_width(1))))
            .map_err(pe)?;
    }
    Ok(())
}

/// A group of bars: one per category, in one colour.
pub struct BarGroup {
    /// Legend text.
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Value per category (`None`: no bar).
    pub values: Vec<Option<f64>>,
    /// Interval `[lo, hi]` per category, drawn as a whisker over the bar
    /// (empty, or `None` for a category: no whisker).
    pub intervals: Vec<Option<[f64; 2]>>,
}

impl BarGroup {
    /// Bars of `source`.
    pub fn of(source: Source, values: Vec<Option<f64>>) -> Self {
        Self::new(source.label(), source.color(), values)
    }

    /// Bars with their own legend text and colour, without whiskers.
    pub fn new(label: impl Into<String>, color: RGBColor, values: Vec<Option<f64>>) -> Self {
        Self {
            label: label.into(),
            color,
            values,
            intervals: Vec::new(),
        }
    }

    /// With a whisker per category.
    pub fn with_intervals(mut self, intervals: Vec<Option<[f64; 2]>>) -> Self {
        self.intervals = intervals;
        self
    }
}

impl BarGroup {
    /// With another legend text.
    pub fn label_as(mut self, l: &str) -> Self {
        self.label = l.into();
        self
    }
}

/// A grouped bar chart over named categories.
pub struct BarChart {
    /// SVG element id.
    pub id: String,
    /// Title.
    pub title: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// x-axis label.
    pub x_label: String,
    /// Category names (short).
    pub categories: Vec<String>,
    /// Groups, drawn side by side in each category.
    pub groups: Vec<BarGroup>,
    /// Image size, px.
    pub size: (u32, u32),
}

impl BarChart {
    /// Render to SVG markup.
    ///
    /// # Errors
    /// When plotters fails to draw.
    pub fn render(&self) -> Result<String> {
        self.render_with(&[])
    }

    /// Render with horizontal lines across the bars (a limit), each with a
    /// legend entry; the legend sits in a strip below the chart, off the bars.
    ///
    /// # Errors
    /// When plotters fails to draw.
    pub fn render_with(&self, hlines: &[HLine]) -> Result<String> {
        let n = self.categories.len().max(1);
        let mut entries: Vec<LegendEntry> = self
            .groups
            .iter()
            .map(|g| LegendEntry {
                label: g.label.clone(),
                color: g.color,
                sample: Sample::Bar,
            })
            .collect();
        for h in hlines {
            entries.push(LegendEntry {
                label: h.label.clone(),
                color: h.color,
                sample: if h.dashed {
                    Sample::Dashed
                } else {
                    Sample::Line
                },
            });
        }
        entries.retain(|e| !e.label.is_empty());
        let rows = legend_rows(&entries, self.size.0);
        let strip = if rows.is_empty() {
            0
        } else {
            LEGEND_ROW_PX * rows.len() as u32 + 10
        };
        let mut hi = 0.0f64;
        let mut lo = 0.0f64;
        for g in &self.groups {
            let ends = g.intervals.iter().flatten().flat_map(|i| i.iter());
            for v in g.values.iter().flatten().chain(ends) {
                if v.is_finite() {
                    hi = hi.max(*v);
                    lo = lo.min(*v);
                }
            }
        }
        // Round-off below zero (−1e-17) is not worth an axis tick.
        if lo < 0.0 && -lo < 1e-9 * hi {
            lo = 0.0;
        }
        for h in hlines {
            if h.y.is_finite() {
                hi = hi.max(h.y);
                lo = lo.min(h.y);
            }
        }
        if hi <= lo {
            hi = lo + 1.0;
        }
        let top = hi + 0.08 * (hi - lo);
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (self.size.0, self.size.1 + strip))
                .into_drawing_area();
            root.fill(&WHITE).map_err(pe)?;
            let (upper, lower) = root.split_vertically(self.size.1);
            let mut chart = ChartBuilder::on(&upper)
                .caption(&self.title, (FONT, 19).into_font().style(FontStyle::Bold))
                .margin(14)
                .margin_right(22)
                .x_label_area_size(52)
                .y_label_area_size(74)
                .build_cartesian_2d(-0.5..(n as f64 - 0.5), lo..top)
                .map_err(pe)?;
            let cats = self.categories.clone();
            let xfmt = move |v: &f64| {
                let r = v.round();
                if (v - r).abs() < 1e-6 && r >= 0.0 && (r as usize) < cats.len() {
                    cats[r as usize].clone()
                } else {
                    String::new()
                }
            };
            let yfmt = |v: &f64| tick(*v);
            chart
                .configure_mesh()
                .disable_x_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .axis_desc_style((FONT, 16))
                .label_style((FONT, 14))
                .light_line_style(RGBColor(0xf0, 0xf2, 0xf5))
                .bold_line_style(RGBColor(0xdd, 0xe1, 0xe7))
                .x_labels(n + 1)
                .x_label_formatter(&xfmt)
                .y_label_formatter(&yfmt)
                .draw()
                .map_err(pe)?;
            let k = self.groups.len().max(1) as f64;
            let width = 0.8 / k;
            for (gi, g) in self.groups.iter().enumerate() {
                let c = g.color;
                let bars: Vec<Rectangle<(f64, f64)>> = g
                    .values
                    .iter()
                    .enumerate()
                    .filter_map(|(ci, v)| {
                        v.filter(|v| v.is_finite()).map(|v| {
                            let x0 = ci as f64 - 0.4 + gi as f64 * width;
                            Rectangle::new([(x0 + 0.01, 0.0), (x0 + width - 0.01, v)], c.filled())
                        })
                    })
                    .collect();
                chart.draw_series(bars).map_err(pe)?;
                let ink = palette::INK.stroke_width(2);
                let cap = 0.18 * width;
                for (ci, iv) in g.intervals.iter().enumerate() {
                    let Some([a, b]) = *iv else { continue };
                    if !(a.is_finite() && b.is_finite()) {
                        continue;
                    }
                    let xc = ci as f64 - 0.4 + (gi as f64 + 0.5) * width;
                    chart
                        .draw_series([
                            PathElement::new(vec![(xc, a), (xc, b)], ink),
                            PathElement::new(vec![(xc - cap, a), (xc + cap, a)], ink),
                            PathElement::new(vec![(xc - cap, b), (xc + cap, b)], ink),
                        ])
                        .map_err(pe)?;
                }
            }
            for h in hlines {
                draw_hline(chart.plotting_area(), (-0.5, h.y), (n as f64 - 0.5, h.y), h)?;
            }
            draw_legend(&lower, &entries, &rows)?;
            root.present().map_err(pe)?;
        }
        Ok(tag_svg(svg, &self.id, &self.title))
    }
}

/// Share of a spectrum's energy whose band a PSD plot shows.
pub const PSD_BAND_SHARE: f64 = 0.999;

/// The frequency axis of a PSD plot, Hz: the band holding
/// [`PSD_BAND_SHARE`] of the energy of every curve (`(f, density)` points,
/// f > 0), cut evenly at both ends (by the running sum of density × bin
/// width), widened by a factor of 2 on each side and kept inside the
/// curves' frequencies. `None` when no curve has energy.
pub fn psd_band(curves: &[&[(f64, f64)]]) -> Option<(f64, f64)> {
    let tail = 0.5 * (1.0 - PSD_BAND_SHARE);
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    let (mut f_first, mut f_last) = (f64::INFINITY, 0.0f64);
    for pts in curves {
        let pts: Vec<(f64, f64)> = pts
            .iter()
            .copied()
            .filter(|&(f, d)| f > 0.0 && d.is_finite() && d >= 0.0)
            .collect();
        if pts.len() < 2 {
            continue;
        }
        f_first = f_first.min(pts[0].0);
        f_last = f_last.max(pts[pts.len() - 1].0);
        let total: f64 = pts.iter().map(|p| p.1).sum();
        if total <= 0.0 {
            continue;
        }
        let mut run = 0.0;
        let mut a = None;
        let mut b = pts[pts.len() - 1].0;
        for &(f, d) in &pts {
            run += d;
            if a.is_none() && run >= tail * total {
                a = Some(f);
            }
            if run >= (1.0 - tail) * total {
                b = f;
                break;
            }
        }
        lo = lo.min(a.unwrap_or(pts[0].0));
        hi = hi.max(b);
    }
    (hi > 0.0 && lo.is_finite()).then(|| ((lo / 2.0).max(f_first), (hi * 2.0).min(f_last)))
}

/// [`decimate_minmax`] of samples in SI, shown in the display unit of
/// `kind`: every value times [`ChannelKind::display_scale`] (an angular rate
/// in deg/s).
pub fn decimate_shown(t: &[f64], y: &[f64], kind: ChannelKind, buckets: usize) -> Vec<(f64, f64)> {
    let mut pts = decimate_minmax(t, y, buckets);
    for p in &mut pts {
        p.1 = kind.to_display(p.1);
    }
    pts
}

/// Reduce a time history to at most `2 × buckets` points, keeping each
/// bucket's minimum and maximum in time order, so peaks survive.
pub fn decimate_minmax(t: &[f64], y: &[f64], buckets: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= 2 * buckets || buckets == 0 {
        return (0..n).map(|i| (t[i], y[i])).collect();
    }
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for b in 0..buckets {
        let i0 = b * n / buckets;
        let i1 = ((b + 1) * n / buckets).max(i0 + 1);
        let (mut imin, mut imax) = (i0, i0);
        for i in i0..i1 {
            if y[i] < y[imin] {
                imin = i;
            }
            if y[i] > y[imax] {
                imax = i;
            }
        }
        let (a, c) = if imin <= imax {
            (imin, imax)
        } else {
            (imax, imin)
        };
        out.push((t[a], y[a]));
        if c != a {
            out.push((t[c], y[c]));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_the_extremes_and_the_order() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 1e-3).collect();
        let mut y: Vec<f64> = t.iter().map(|t| (t * 7.0).sin()).collect();
        y[4321] = 5.0;
        y[8765] = -6.0;
        let d = decimate_minmax(&t, &y, 300);
        assert!(d.len() <= 600);
        assert!(d.iter().any(|p| p.1 == 5.0));
        assert!(d.iter().any(|p| p.1 == -6.0));
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn a_curve_leaving_the_plot_is_cut_at_the_edge_not_drawn_along_it() {
        // Up through the top edge at x = 1.5 and back down at x = 3.5.
        let pts = [(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 2.0), (4.0, 0.0)];
        let runs = clip_polyline(&pts, (0.0, 4.0), (0.0, 1.5), false, false);
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0], vec![(0.0, 0.0), (1.0, 1.0), (1.5, 1.5)]);
        assert_eq!(runs[1].first(), Some(&(3.25, 1.5)));
        assert_eq!(runs[1].last(), Some(&(4.0, 0.0)));
        // No point of a run lies outside the box.
        for r in &runs {
            assert!(r.iter().all(|p| p.1 <= 1.5 + 1e-12 && p.1 >= 0.0));
        }
        // A segment crossing the whole box is kept between its crossings.
        let through = clip_polyline(
            &[(-1.0, 0.5), (5.0, 0.5)],
            (0.0, 4.0),
            (0.0, 1.0),
            false,
            false,
        );
        assert_eq!(through, vec![vec![(0.0, 0.5), (4.0, 0.5)]]);
        // A point that is not finite breaks the line.
        let broken = clip_polyline(
            &[
                (0.0, 0.1),
                (1.0, 0.2),
                (2.0, f64::NAN),
                (3.0, 0.3),
                (4.0, 0.4),
            ],
            (0.0, 4.0),
            (0.0, 1.0),
            false,
            false,
        );
        assert_eq!(broken.len(), 2);
        // On a log axis the crossing is interpolated in log coordinates:
        // from 1e-8 to 1 the line crosses 1e-4 half way.
        let log = clip_polyline(
            &[(0.0, 1e-8), (2.0, 1.0)],
            (0.0, 2.0),
            (1e-4, 10.0),
            false,
            true,
        );
        assert!((log[0][0].0 - 1.0).abs() < 1e-9, "{log:?}");
        assert!((log[0][0].1 / 1e-4 - 1.0).abs() < 1e-9);
        // Wholly outside: nothing.
        assert!(
            clip_polyline(
                &[(0.0, 5.0), (1.0, 6.0)],
                (0.0, 1.0),
                (0.0, 1.0),
                false,
                false
            )
            .is_empty()
        );
    }

    #[test]
    fn log_axis_labels_share_one_notation() {
        let psd = AxisLabels::new(Scale::Log, (1e-7, 0.3));
        assert_eq!(psd.label(1e-6), "1e-6");
        assert_eq!(psd.label(0.1), "1e-1");
        let f = AxisLabels::new(Scale::Log, (0.2, 30.0));
        assert_eq!(f.label(0.2), "0.2");
        assert_eq!(f.label(20.0), "20");
        let lin = AxisLabels::new(Scale::Linear, (0.0, 10.0));
        assert_eq!(lin.label(2.5), "2.5");
        assert_eq!(
            AxisLabels::new(Scale::Linear, (-0.3, 0.3)).label(-3e-17),
            "0"
        );
    }

    #[test]
    fn log_key_points_cover_the_whole_range() {
        // 0.1–30 Hz: 1, 2, 5 of every decade, the first decade included.
        let (b, l) = log_key_points((0.1, 30.0));
        let want = [0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0];
        assert_eq!(b.len(), want.len(), "{b:?}");
        for (x, w) in b.iter().zip(want) {
            assert!((x / w - 1.0).abs() < 1e-12, "{b:?}");
        }
        assert!(l.len() > b.len());
        // 3.8–600 mm: labels start below the first decade.
        let (b, _) = log_key_points((3.0, 600.0));
        assert!((b[0] - 5.0).abs() < 1e-12, "{b:?}");
        // Seven decades: the decades only.
        let (b, _) = log_key_points((1e-7, 0.3));
        assert_eq!(b.len(), 7, "{b:?}");
        // Less than a decade: every multiple.
        let (b, _) = log_key_points((2.0, 8.0));
        assert_eq!(b.len(), 7, "{b:?}");
    }

    #[test]
    fn the_psd_band_holds_the_energy() {
        // A peak at 1 Hz on a floor: the band is around the peak, not 0–25 Hz.
        let pts: Vec<(f64, f64)> = (1..=500)
            .map(|k| {
                let f = 0.05 * k as f64;
                (f, 1e-9 + (-(f - 1.0).powi(2) / 0.01).exp())
            })
            .collect();
        let (lo, hi) = psd_band(&[&pts]).unwrap();
        assert!(lo > 0.3 && lo < 0.9, "{lo}");
        assert!(hi > 1.1 && hi < 3.0, "{hi}");
        assert!(psd_band(&[&[(1.0, 0.0), (2.0, 0.0)]]).is_none());
    }

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(0.0), "0");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(10.0), "10");
        assert_eq!(tick(0.125), "0.125");
        assert_eq!(tick(1234.0), "1234");
        assert_eq!(tick(1e-5), "1e-5");
    }

    #[test]
    fn a_plot_is_an_svg_with_its_id_and_paths() {
        let mut p = XyPlot::new("plot-test", "Test <1>", "x [s]", "y [m]");
        p.series.push(Series::of(
            Source::Linear,
            vec![(0.0, 0.0), (1.0, 1.0), (2.0, 0.5)],
        ));
        p.series
            .push(Series::of(Source::Undelayed, vec![(0.0, 1.0), (2.0, 0.0)]));
        p.vlines.push(VLine {
            label: "mark".into(),
            color: palette::MARK,
            x: 1.0,
        });
        let svg = p.render().unwrap();
        assert!(
            svg.starts_with("<svg id=\"plot-test\" class=\"plot\""),
            "{}",
            &svg[..80]
        );
        assert!(svg.contains("Test &lt;1&gt;"));
        assert!(svg.contains("<polyline") || svg.contains("<path"));
        let mut q = XyPlot::new("plot-log", "Log", "f [Hz]", "|H| [-]");
        q.x_scale = Scale::Log;
        q.y_scale = Scale::Log;
        q.series.push(Series::of(
            Source::Nonlinear,
            vec![(0.1, 1.0), (1.0, 3.0), (10.0, 0.01), (20.0, 0.0)],
        ));
        assert!(q.render().unwrap().contains("plot-log"));
        let b = BarChart {
            id: "bars".into(),
            title: "Bars".into(),
            y_label: "N".into(),
            x_label: "station".into(),
            categories: vec!["1".into(), "2".into()],
            groups: vec![BarGroup::of(Source::Linear, vec![Some(1.0), None])],
            size: (400, 300),
        };
        assert!(b.render().unwrap().contains("<rect"));
    }
}

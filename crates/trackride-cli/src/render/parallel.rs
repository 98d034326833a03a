//! Parallel-coordinates plots made with plotters: one polyline per item
//! over vertical axes, each axis scaled from its own minimum (bottom) to
//! its maximum (top), labelled with both.

use anyhow::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::plots::{
    LEGEND_ROW_PX, LegendEntry, Sample, draw_legend, legend_rows, palette, pe, tag_svg, tick,
};

const FONT: &str = "sans-serif";

/// One vertical axis.
#[derive(Clone, Debug)]
pub struct Axis {
    /// Name under the axis (short; wrapped at `_`, `.` and spaces).
    pub label: String,
    /// Value at the bottom.
    pub lo: f64,
    /// Value at the top (equal to `lo`: a constant, drawn at mid-height).
    pub hi: f64,
}

impl Axis {
    /// The axis spanning the finite values of `values` (0 to 1 when there
    /// are none).
    pub fn spanning(label: impl Into<String>, values: impl IntoIterator<Item = f64>) -> Self {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            (lo, hi) = (0.0, 1.0);
        }
        Self {
            label: label.into(),
            lo,
            hi,
        }
    }

    /// `v` on the axis, 0 (bottom) to 1 (top); 0.5 on a constant axis;
    /// `None` when not finite.
    fn place(&self, v: f64) -> Option<f64> {
        if !v.is_finite() {
            return None;
        }
        let span = self.hi - self.lo;
        if span.abs() <= 1e-12 * (1.0 + self.hi.abs()) {
            Some(0.5)
        } else {
            Some(((v - self.lo) / span).clamp(0.0, 1.0))
        }
    }
}

/// Polylines in one style, with a legend entry.
#[derive(Clone, Debug)]
pub struct LineGroup {
    /// Legend text (empty: no entry).
    pub label: String,
    /// Colour.
    pub color: RGBColor,
    /// Opacity, 0–1.
    pub opacity: f64,
    /// Stroke width, px.
    pub width: u32,
    /// Dashed.
    pub dashed: bool,
    /// One row per polyline: a value per axis (a non-finite value breaks
    /// the line there).
    pub rows: Vec<Vec<f64>>,
}

impl LineGroup {
    /// Opaque lines of width 1.
    pub fn new(label: impl Into<String>, color: RGBColor, rows: Vec<Vec<f64>>) -> Self {
        Self {
            label: label.into(),
            color,
            opacity: 1.0,
            width: 1,
            dashed: false,
            rows,
        }
    }
}

/// A parallel-coordinates plot; groups are drawn in order (the last on top).
pub struct ParallelPlot {
    /// SVG element id.
    pub id: String,
    /// Title.
    pub title: String,
    /// Axes, left to right.
    pub axes: Vec<Axis>,
    /// Line groups.
    pub groups: Vec<LineGroup>,
    /// Size of the chart, px; the legend strip below adds to the height.
    pub size: (u32, u32),
}

/// `label` broken into lines of at most about `chars` characters, at `_`,
/// `.` or spaces (kept at the end of the line they close); at most 3 lines,
/// the last one cut with `…`.
fn wrap(label: &str, chars: usize) -> Vec<String> {
    let chars = chars.max(4);
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    let mut word = String::new();
    let flush = |cur: &mut String, word: &mut String, lines: &mut Vec<String>| {
        if cur.chars().count() + word.chars().count() > chars && !cur.is_empty() {
            lines.push(std::mem::take(cur));
        }
        cur.push_str(word);
        word.clear();
    };
    for ch in label.chars() {
        word.push(ch);
        if matches!(ch, '_' | '.' | ' ') {
            flush(&mut cur, &mut word, &mut lines);
        }
    }
    flush(&mut cur, &mut word, &mut lines);
    if !cur.is_empty() {
        lines.push(cur);
    }
    if lines.len() > 3 {
        lines.truncate(3);
        lines[2].push('…');
    }
    for l in &mut lines {
        if l.chars().count() > chars + 2 {
            *l = l.chars().take(chars + 1).collect::<String>() + "…";
        }
    }
    lines
}

impl ParallelPlot {
    /// Render to SVG markup.
    ///
    /// # Errors
    /// When plotters fails to draw.
    pub fn render(&self) -> Result<String> {
        let n = self.axes.len().max(1);
        let entries: Vec<LegendEntry> = self
            .groups
            .iter()
            .filter(|g| !g.label.is_empty())
            .map(|g| LegendEntry {
                label: g.label.clone(),
                color: g.color,
                sample: if g.dashed {
                    Sample::Dashed
                } else {
                    Sample::Line
                },
            })
            .collect();
        let rows = legend_rows(&entries, self.size.0);
        let strip = if rows.is_empty() {
            0
        } else {
            LEGEND_ROW_PX * rows.len() as u32 + 10
        };
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (self.size.0, self.size.1 + strip))
                .into_drawing_area();
            root.fill(&WHITE).map_err(pe)?;
            let (upper, lower) = root.split_vertically(self.size.1);
            // Below the axes: the min label and up to 3 lines of name.
            let chart = ChartBuilder::on(&upper)
                .caption(&self.title, (FONT, 19).into_font().style(FontStyle::Bold))
                .margin(14)
                .margin_left(30)
                .margin_right(30)
                .build_cartesian_2d(-0.5..(n as f64 - 0.5), -0.25..1.1)
                .map_err(pe)?;
            let area = chart.plotting_area();
            for g in &self.groups {
                let style = g.color.mix(g.opacity).stroke_width(g.width);
                for row in &g.rows {
                    // Runs of finite values, each one path.
                    let mut run: Vec<(f64, f64)> = Vec::new();
                    let mut paths = Vec::new();
                    for (i, axis) in self.axes.iter().enumerate() {
                        match row.get(i).and_then(|v| axis.place(*v)) {
                            Some(y) => run.push((i as f64, y)),
                            None => paths.push(std::mem::take(&mut run)),
                        }
                    }
                    paths.push(run);
                    for p in paths.into_iter().filter(|p| p.len() >= 2) {
                        if g.dashed {
                            area.draw(&plotters::element::DashedPathElement::new(p, 6, 4, style))
                                .map_err(pe)?;
                        } else {
                            area.draw(&PathElement::new(p, style)).map_err(pe)?;
                        }
                    }
                }
            }
            let px_per_axis = (self.size.0 as f64 - 60.0) / n as f64;
            let chars = (px_per_axis / 7.0) as usize;
            let top = TextStyle::from((FONT, 13).into_font())
                .color(&palette::INK)
                .pos(Pos::new(HPos::Center, VPos::Bottom));
            let below = TextStyle::from((FONT, 13).into_font())
                .color(&palette::INK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            let name = TextStyle::from((FONT, 13).into_font().style(FontStyle::Bold))
                .color(&palette::INK)
                .pos(Pos::new(HPos::Center, VPos::Top));
            for (i, axis) in self.axes.iter().enumerate() {
                let x = i as f64;
                area.draw(&PathElement::new(
                    vec![(x, 0.0), (x, 1.0)],
                    palette::INK.stroke_width(1),
                ))
                .map_err(pe)?;
                let constant = axis.place(axis.lo) == Some(0.5);
                if constant {
                    area.draw(&Text::new(
                        format!("{} (constant)", tick(axis.lo)),
                        (x, 1.02),
                        top.clone(),
                    ))
                    .map_err(pe)?;
                } else {
                    area.draw(&Text::new(tick(axis.hi), (x, 1.02), top.clone()))
                        .map_err(pe)?;
                    area.draw(&Text::new(tick(axis.lo), (x, -0.03), below.clone()))
                        .map_err(pe)?;
                }
                // In the root's pixels (its origin is the image's).
                let (px, y0) = area.map_coordinate(&(x, -0.03));
                for (k, line) in wrap(&axis.label, chars).into_iter().enumerate() {
                    root.draw(&Text::new(
                        line,
                        (px, y0 + 20 + 16 * k as i32),
                        name.clone(),
                    ))
                    .map_err(pe)?;
                }
            }
            draw_legend(&lower, &entries, &rows)?;
            root.present().map_err(pe)?;
        }
        Ok(tag_svg(svg, &self.id, &self.title))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_wrap_at_separators() {
        assert_eq!(wrap("short", 20), vec!["short"]);
        let w = wrap("compression_n_s_per_m", 10);
        assert!(w.len() >= 2, "{w:?}");
        assert_eq!(w.concat(), "compression_n_s_per_m");
    }

    #[test]
    fn a_parallel_plot_draws_its_lines_and_axes() {
        let p = ParallelPlot {
            id: "pc".into(),
            title: "PC".into(),
            axes: vec![
                Axis::spanning("a", [0.0, 1.0]),
                Axis::spanning("b", [5.0, 5.0]),
                Axis::spanning("c", [f64::NAN]),
            ],
            groups: vec![LineGroup::new(
                "lines",
                palette::MARK,
                vec![vec![0.0, 5.0, f64::NAN], vec![1.0, 5.0, 2.0]],
            )],
            size: (600, 300),
        };
        let svg = p.render().unwrap();
        assert!(svg.starts_with("<svg id=\"pc\""));
        assert!(svg.contains("constant"));
        assert!(!svg.contains("NaN"));
        assert!(svg.matches("<polyline").count() + svg.matches("<path").count() >= 5);
    }
}

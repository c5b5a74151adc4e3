//! Line plots as SVG, drawn with plotters (its SVG backend: no fonts needed): stacked panels,
//! each with a title, axis titles with units, round tick values and a legend; every label is
//! escaped (user-given names go through plotters' text escaping).
//!
//! ```
//! use planner::svg::{document, Curve, Panel};
//! let panel = Panel::new("a <title>", "time", "value", vec![Curve {
//!     label: "x & y".into(),
//!     points: vec![(0.0, 0.0), (1.0, 0.139), (2.0, -0.393)],
//! }]);
//! let svg = document(&[panel]);
//! assert!(svg.starts_with("<svg") && svg.contains("a &lt;title&gt;") && svg.contains("x &amp; y"));
//! ```

use plotters::prelude::*;

/// One curve: a label and its points.
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
}

/// One panel of a figure.
pub struct Panel {
    /// Title.
    pub title: String,
    /// Title of the x axis, with its unit.
    pub x_label: String,
    /// Title of the y axis, with its unit.
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Equal scales on both axes (a path in the plane).
    pub equal: bool,
}

impl Panel {
    /// A panel with independent axis scales.
    pub fn new(title: &str, x_label: &str, y_label: &str, curves: Vec<Curve>) -> Panel {
        Panel {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            curves,
            equal: false,
        }
    }

    /// The same panel with equal axis scales.
    pub fn equal_axes(mut self) -> Panel {
        self.equal = true;
        self
    }
}

const COLORS: [RGBColor; 8] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x17, 0xbe, 0xcf),
];

const WIDTH: u32 = 760;
const HEIGHT: u32 = 300;

/// The data range of `curves`, widened by 5 % (and to a unit interval when flat).
fn bounds(curves: &[Curve], equal: bool) -> ((f64, f64), (f64, f64)) {
    let pts = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let widen = |a: f64, b: f64| {
        if !(a.is_finite() && b.is_finite()) {
            (0.0, 1.0)
        } else if b - a <= 1e-12 * a.abs().max(b.abs()).max(1e-300) {
            (a - 0.5, b + 0.5)
        } else {
            (a - 0.05 * (b - a), b + 0.05 * (b - a))
        }
    };
    let (mut x, mut y) = (widen(x0, x1), widen(y0, y1));
    if equal {
        // the plot area is about (WIDTH − 60) × (HEIGHT − 70) pixels
        let aspect = (WIDTH as f64 - 60.0) / (HEIGHT as f64 - 70.0);
        let (wx, wy) = (x.1 - x.0, y.1 - y.0);
        if wx / wy < aspect {
            let c = 0.5 * (x.0 + x.1);
            x = (c - 0.5 * wy * aspect, c + 0.5 * wy * aspect);
        } else {
            let c = 0.5 * (y.0 + y.1);
            y = (c - 0.5 * wx / aspect, c + 0.5 * wx / aspect);
        }
    }
    (x, y)
}

/// A tick value as people write it: `0.3`, not `0.30000000000000004`; no negative zero.
fn tick(v: &f64) -> String {
    let v = *v;
    if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        return format!("{v:.2e}");
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

fn panel(area: &DrawingArea<SVGBackend, plotters::coord::Shift>, p: &Panel) -> Result<(), String> {
    let ((x0, x1), (y0, y1)) = bounds(&p.curves, p.equal);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .light_line_style(RGBColor(0xee, 0xee, 0xee))
        .draw()
        .map_err(|e| e.to_string())?;
    for (i, c) in p.curves.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        chart
            .draw_series(LineSeries::new(
                c.points.iter().copied(),
                color.stroke_width(2),
            ))
            .map_err(|e| e.to_string())?
            .label(&c.label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(RGBColor(0xcc, 0xcc, 0xcc))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

pub use crate::xml::escape;

/// An SVG document with one panel per entry, stacked vertically.
pub fn document(panels: &[Panel]) -> String {
    let mut out = String::new();
    {
        let height = HEIGHT * panels.len().max(1) as u32;
        let root = SVGBackend::with_string(&mut out, (WIDTH, height)).into_drawing_area();
        let drawn = root.fill(&WHITE).map_err(|e| e.to_string()).and_then(|_| {
            let areas = root.split_evenly((panels.len().max(1), 1));
            panels.iter().zip(&areas).try_for_each(|(p, a)| panel(a, p))
        });
        if let Err(e) = drawn.and_then(|_| root.present().map_err(|e| e.to_string())) {
            // plotters only fails on a backend error, which an in-memory string cannot have
            return format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><text y=\"20\">plot failed: {}</text></svg>\n", e.replace('<', "&lt;"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_written_as_people_write_them() {
        assert_eq!(tick(&0.30000000000000004), "0.3");
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&-1e-17), "-1.00e-17");
        assert_eq!(tick(&45.0), "45");
        assert_eq!(tick(&0.035), "0.035");
        assert_eq!(tick(&2.5e6), "2.50e6");
    }

    #[test]
    fn user_names_are_escaped_in_every_figure() {
        let p = Panel::new(
            "<hand \"x\">",
            "t",
            "y & z",
            vec![Curve {
                label: "f<1>".into(),
                points: vec![(0.0, 1.0), (1.0, 2.0)],
            }],
        );
        let svg = document(&[p]);
        assert!(
            !svg.contains("<hand") && !svg.contains("f<1>") && !svg.contains("y & z"),
            "{svg}"
        );
        assert_eq!(escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
    }
}

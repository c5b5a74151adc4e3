//! Minimal SVG line plots (no dependencies): states and inputs over time, and a path in the
//! plane. Enough to look at a plan; not a plotting library.

/// One curve: a label and its points.
pub struct Curve {
    /// Legend label.
    pub label: String,
    /// Points `(x, y)`.
    pub points: Vec<(f64, f64)>,
}

const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

fn bounds(curves: &[Curve]) -> (f64, f64, f64, f64) {
    let pts = curves.iter().flat_map(|c| c.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        x1 = x0 + 1.0;
    }
    if y1.partial_cmp(&y0) != Some(std::cmp::Ordering::Greater) {
        y0 -= 0.5;
        y1 += 0.5;
    }
    (x0, x1, y0, y1)
}

/// A panel of curves with axes, tick labels and a legend, `w × h` pixels, at offset `oy`.
fn panel(title: &str, curves: &[Curve], w: f64, h: f64, oy: f64, equal: bool) -> String {
    let (mut x0, mut x1, mut y0, mut y1) = bounds(curves);
    let (l, r, t, b) = (60.0, 140.0, 30.0, 40.0);
    let (pw, ph) = (w - l - r, h - t - b);
    if equal {
        let s = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1, y0, y1) = (
            cx - s * pw / 2.0,
            cx + s * pw / 2.0,
            cy - s * ph / 2.0,
            cy + s * ph / 2.0,
        );
    }
    let sx = |x: f64| l + (x - x0) / (x1 - x0) * pw;
    let sy = |y: f64| oy + t + ph - (y - y0) / (y1 - y0) * ph;
    let mut s = format!(
        "<text x=\"{}\" y=\"{}\" font-size=\"14\" font-family=\"sans-serif\">{title}</text>\n<rect x=\"{l}\" y=\"{}\" width=\"{pw}\" height=\"{ph}\" fill=\"none\" stroke=\"#888\"/>\n",
        l,
        oy + 18.0,
        oy + t
    );
    for i in 0..=4 {
        let (fx, fy) = (
            x0 + (x1 - x0) * i as f64 / 4.0,
            y0 + (y1 - y0) * i as f64 / 4.0,
        );
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" text-anchor=\"middle\" font-family=\"sans-serif\">{fx:.3}</text>\n<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\" text-anchor=\"end\" font-family=\"sans-serif\">{fy:.3}</text>\n",
            sx(fx),
            oy + t + ph + 15.0,
            l - 5.0,
            sy(fy) + 3.0
        ));
    }
    for (i, c) in curves.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts: Vec<String> = c
            .points
            .iter()
            .map(|&(x, y)| format!("{:.2},{:.2}", sx(x), sy(y)))
            .collect();
        s.push_str(&format!(
            "<polyline fill=\"none\" stroke=\"{color}\" stroke-width=\"1.5\" points=\"{}\"/>\n",
            pts.join(" ")
        ));
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"12\" fill=\"{color}\" font-family=\"sans-serif\">{}</text>\n",
            l + pw + 10.0,
            oy + t + 15.0 + 16.0 * i as f64,
            c.label
        ));
    }
    s
}

/// An SVG document with stacked panels `(title, curves, equal_axes)`.
pub fn document(panels: &[(String, Vec<Curve>, bool)]) -> String {
    let (w, h) = (800.0, 300.0);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{}\" viewBox=\"0 0 {w} {}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        h * panels.len() as f64,
        h * panels.len() as f64
    );
    for (i, (title, curves, equal)) in panels.iter().enumerate() {
        s.push_str(&panel(title, curves, w, h, h * i as f64, *equal));
    }
    s.push_str("</svg>\n");
    s
}

//! Small, dependency-free SVG line plots: axes with ticks and labels, a legend, linear or
//! logarithmic axes.
//!
//! Written by hand rather than with `plotters` to keep the binary small and the output
//! stable and readable (plain `<polyline>`s, no embedded fonts). Ticks use the "nice numbers"
//! rule (steps of 1, 2 or 5 × 10ᵏ; Heckbert, *Nice numbers for graph labels*, Graphics Gems,
//! 1990) on linear axes and decades on logarithmic axes. Non-finite samples break a curve.

use std::fmt::Write as _;

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (non-positive values are dropped).
    Log,
}

/// One curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`).
    pub y: Vec<f64>,
    /// Dashed line (e.g. a bound).
    pub dashed: bool,
}

/// A plot description.
#[derive(Clone, Debug)]
pub struct Plot {
    /// Title above the plot.
    pub title: String,
    /// Label of the horizontal axis.
    pub x_label: String,
    /// Label of the vertical axis.
    pub y_label: String,
    /// Horizontal scale.
    pub x_scale: Scale,
    /// Vertical scale.
    pub y_scale: Scale,
    /// The curves.
    pub series: Vec<Series>,
}

const W: f64 = 640.0;
const H: f64 = 400.0;
const LEFT: f64 = 72.0;
const RIGHT: f64 = 20.0;
const TOP: f64 = 36.0;
const BOTTOM: f64 = 52.0;
const COLORS: [&str; 8] =
    ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"];

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn transform(v: f64, scale: Scale) -> Option<f64> {
    match scale {
        Scale::Linear => v.is_finite().then_some(v),
        Scale::Log => (v > 0.0 && v.is_finite()).then(|| v.log10()),
    }
}

/// A "nice" step of 1, 2 or 5 × 10ᵏ giving about `target` intervals over `span`.
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f < 1.5 {
        1.0
    } else if f < 3.0 {
        2.0
    } else if f < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Range and tick positions (in transformed units) of one axis.
fn axis(values: impl Iterator<Item = f64>, scale: Scale) -> (f64, f64, Vec<f64>) {
    let (mut lo, mut hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo, hi) = (lo - pad, hi + pad);
    }
    match scale {
        Scale::Log => {
            let (lo, hi) = (lo.floor(), hi.ceil());
            let step = ((hi - lo) / 8.0).ceil().max(1.0);
            let mut ticks = Vec::new();
            let mut t = lo;
            while t <= hi + 1e-9 {
                ticks.push(t);
                t += step;
            }
            (lo, hi, ticks)
        }
        Scale::Linear => {
            let step = nice_step(hi - lo, 6.0);
            let (lo, hi) = ((lo / step).floor() * step, (hi / step).ceil() * step);
            let n = ((hi - lo) / step).round() as usize;
            (lo, hi, (0..=n).map(|k| lo + k as f64 * step).collect())
        }
    }
}

fn tick_label(t: f64, scale: Scale) -> String {
    match scale {
        Scale::Log => {
            let e = t.round() as i32;
            match e {
                0 => "1".into(),
                1 => "10".into(),
                -1 => "0.1".into(),
                _ => format!("1e{e}"),
            }
        }
        Scale::Linear => {
            let s = format!("{:.6}", t);
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" { "0".into() } else { s.to_owned() }
        }
    }
}

/// Renders `plot` as a standalone SVG document.
pub fn render(plot: &Plot) -> String {
    let xs =
        plot.series.iter().flat_map(|s| s.x.iter().filter_map(|&v| transform(v, plot.x_scale)));
    let (x0, x1, xt) = axis(xs, plot.x_scale);
    let ys = plot.series.iter().flat_map(|s| {
        s.x.iter()
            .zip(&s.y)
            .filter(|(x, _)| transform(**x, plot.x_scale).is_some())
            .filter_map(|(_, &v)| transform(v, plot.y_scale))
    });
    let (y0, y1, yt) = axis(ys, plot.y_scale);
    let pw = W - LEFT - RIGHT;
    let ph = H - TOP - BOTTOM;
    let px = |v: f64| LEFT + (v - x0) / (x1 - x0) * pw;
    let py = |v: f64| TOP + ph - (v - y0) / (y1 - y0) * ph;
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(o, r#"<rect x="0" y="0" width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="15">{}</text>"#,
        W / 2.0,
        escape(&plot.title)
    );
    // Grid and ticks.
    for &t in &xt {
        let x = px(t);
        let _ = writeln!(
            o,
            r##"<line x1="{x:.2}" y1="{TOP}" x2="{x:.2}" y2="{:.2}" stroke="#e0e0e0"/>"##,
            TOP + ph
        );
        let _ = writeln!(
            o,
            r#"<text x="{x:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
            TOP + ph + 16.0,
            escape(&tick_label(t, plot.x_scale))
        );
    }
    for &t in &yt {
        let y = py(t);
        let _ = writeln!(
            o,
            r##"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#e0e0e0"/>"##,
            LEFT + pw
        );
        let _ = writeln!(
            o,
            r#"<text x="{:.2}" y="{:.2}" text-anchor="end">{}</text>"#,
            LEFT - 6.0,
            y + 4.0,
            escape(&tick_label(t, plot.y_scale))
        );
    }
    let _ = writeln!(
        o,
        r#"<rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        o,
        r#"<text x="{:.2}" y="{:.2}" text-anchor="middle">{}</text>"#,
        LEFT + pw / 2.0,
        H - 12.0,
        escape(&plot.x_label)
    );
    let _ = writeln!(
        o,
        r#"<text x="16" y="{:.2}" text-anchor="middle" transform="rotate(-90 16 {:.2})">{}</text>"#,
        TOP + ph / 2.0,
        TOP + ph / 2.0,
        escape(&plot.y_label)
    );
    // Curves, broken at non-finite or non-positive (log) samples.
    for (k, s) in plot.series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        let dash = if s.dashed { r#" stroke-dasharray="6 4""# } else { "" };
        let mut run: Vec<String> = Vec::new();
        let flush = |run: &mut Vec<String>, o: &mut String| {
            if run.len() > 1 {
                let _ = writeln!(
                    o,
                    r#"<polyline fill="none" stroke="{color}" stroke-width="1.8"{dash} points="{}"/>"#,
                    run.join(" ")
                );
            }
            run.clear();
        };
        for (&x, &y) in s.x.iter().zip(&s.y) {
            match (transform(x, plot.x_scale), transform(y, plot.y_scale)) {
                (Some(a), Some(b)) => run.push(format!("{:.2},{:.2}", px(a), py(b))),
                _ => flush(&mut run, &mut o),
            }
        }
        flush(&mut run, &mut o);
        // Legend entry.
        let ly = TOP + 14.0 + 16.0 * k as f64;
        let lx = LEFT + pw - 150.0;
        let _ = writeln!(
            o,
            r#"<line x1="{lx:.2}" y1="{ly:.2}" x2="{:.2}" y2="{ly:.2}" stroke="{color}" stroke-width="2"{dash}/>"#,
            lx + 22.0
        );
        let _ = writeln!(
            o,
            r#"<text x="{:.2}" y="{:.2}">{}</text>"#,
            lx + 28.0,
            ly + 4.0,
            escape(&s.label)
        );
    }
    o.push_str("</svg>\n");
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_ticks_and_log_decades() {
        let (lo, hi, t) = axis([0.03, 0.97].into_iter(), Scale::Linear);
        assert_eq!((lo, hi), (0.0, 1.0));
        assert_eq!(t.len(), 6);
        let (lo, hi, t) = axis([-1.3, 2.2].into_iter(), Scale::Log);
        assert_eq!((lo, hi), (-2.0, 3.0));
        assert_eq!(t, vec![-2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
        assert_eq!(tick_label(-1.0, Scale::Log), "0.1");
        assert_eq!(tick_label(0.5, Scale::Linear), "0.5");
    }

    #[test]
    fn renders_balanced_markup_with_legend() {
        let p = Plot {
            title: "a < b".into(),
            x_label: "t".into(),
            y_label: "y".into(),
            x_scale: Scale::Log,
            y_scale: Scale::Linear,
            series: vec![Series {
                label: "y1".into(),
                x: vec![0.0, 0.1, 1.0, 10.0],
                y: vec![1.0, 2.0, f64::NAN, 3.0],
                dashed: false,
            }],
        };
        let s = render(&p);
        assert!(s.starts_with("<svg") && s.ends_with("</svg>\n"));
        assert!(s.contains("a &lt; b"));
        // x = 0 is dropped on a log axis and the NaN breaks the curve: no polyline of ≥ 2 points
        // spans the gap, so only the legend line and grid remain for this series.
        assert_eq!(s.matches("<polyline").count(), 0);
        assert!(s.contains(">y1</text>"));
    }
}

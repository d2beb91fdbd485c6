//! Small, dependency-free SVG line plots: axes with ticks and labels, a grid, a legend, linear
//! or logarithmic axes, reference lines, markers.
//!
//! Written by hand rather than with `plotters` to keep the binary small and the output
//! stable and readable (plain `<polyline>`s, no embedded fonts). Ticks use the "nice numbers"
//! rule (steps of 1, 2 or 5 × 10ᵏ; Heckbert, *Nice numbers for graph labels*, Graphics Gems,
//! 1990) on linear axes and decades (with 2…9 minor grid lines over few decades) on logarithmic
//! axes. Non-finite samples break a curve. Curves are clipped to the plot area, so a trace left
//! out of the autoscale (a diverging, unstable response) cannot squash the others.

use std::fmt::Write as _;

/// Axis scale.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear.
    Linear,
    /// Base-10 logarithmic (non-positive values are dropped).
    Log,
}

/// How a curve is stroked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    /// A solid line.
    Solid,
    /// Dashed (a bound, a perturbed response).
    Dashed,
    /// Dotted (a reference signal).
    Dotted,
    /// No line: markers only (a scatter of poles).
    Markers,
}

/// One curve.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates (same length as `x`; extra samples of the longer one are ignored).
    pub y: Vec<f64>,
    /// Stroke style.
    pub line: Line,
    /// Palette index (`None`: the series' position in the plot).
    pub color: Option<usize>,
    /// Draw a dot at every sample (for short sequences such as D-K iterations).
    pub markers: bool,
    /// Drawn thicker (the curve that matters most, e.g. the best D-K iteration).
    pub bold: bool,
    /// Whether the axis ranges include this curve (`false` for a diverging trace, which is
    /// then clipped at the plot border).
    pub autoscale: bool,
}

impl Series {
    /// A solid curve in the next palette colour, included in the autoscale.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            label: label.into(),
            x,
            y,
            line: Line::Solid,
            color: None,
            markers: false,
            bold: false,
            autoscale: true,
        }
    }

    /// The same curve, drawn thicker.
    pub fn with_bold(mut self) -> Self {
        self.bold = true;
        self
    }

    /// The same curve with stroke `line`.
    pub fn with_line(mut self, line: Line) -> Self {
        self.line = line;
        self
    }

    /// The same curve in palette colour `k`.
    pub fn with_color(mut self, k: usize) -> Self {
        self.color = Some(k);
        self
    }

    /// The same curve with a dot at every sample.
    pub fn with_markers(mut self) -> Self {
        self.markers = true;
        self
    }

    /// The same curve, included in the axis ranges or not.
    pub fn with_autoscale(mut self, autoscale: bool) -> Self {
        self.autoscale = autoscale;
        self
    }
}

/// A horizontal reference line across the plot (μ = 1, a step's target value).
#[derive(Clone, Debug)]
pub struct HLine {
    /// Ordinate.
    pub y: f64,
    /// Text written at its right end.
    pub label: String,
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
    /// Ticks at whole numbers only on the horizontal axis (iteration counts).
    pub integer_x: bool,
    /// Horizontal reference lines (included in the vertical range).
    pub hlines: Vec<HLine>,
    /// The curves.
    pub series: Vec<Series>,
}

impl Plot {
    /// An empty plot with these labels and scales.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x_scale: Scale,
        y_scale: Scale,
    ) -> Self {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_scale,
            y_scale,
            integer_x: false,
            hlines: Vec::new(),
            series: Vec::new(),
        }
    }

    /// `true` when something would be drawn: a curve with two consecutive drawable samples,
    /// or one drawable marker.
    pub fn has_curve(&self) -> bool {
        self.series.iter().any(|s| {
            let mut run = 0usize;
            let mut any = false;
            for p in drawable(s, self) {
                run = if p.is_some() { run + 1 } else { 0 };
                any |= p.is_some();
                if run >= 2 {
                    return true;
                }
            }
            (s.markers || s.line == Line::Markers) && any
        })
    }
}

const W: f64 = 720.0;
const H: f64 = 440.0;
const LEFT: f64 = 76.0;
const RIGHT: f64 = 24.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 56.0;
/// Fraction of each axis range added on both sides when markers are drawn, so that a marker
/// on the data's extreme is not cut in half by the border.
const MARKER_PAD: f64 = 0.04;
/// A polyline's points may move by this many pixels when simplified (invisible at 1.8 px
/// strokes; a 2000-sample response shrinks to the points where it bends).
const SIMPLIFY_PX: f64 = 0.2;
/// Legend entries shown before "… n more".
const LEGEND_MAX: usize = 12;
/// Tableau-10 palette: distinguishable, and readable in grey print.
const COLORS: [&str; 10] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#7f7f7f",
];

/// Escapes text for XML content and attribute values.
pub fn escape(s: &str) -> String {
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

/// Range and tick positions (in transformed units) of one axis; `integer` forces whole-number
/// steps on a linear axis.
fn axis(values: impl Iterator<Item = f64>, scale: Scale, integer: bool) -> (f64, f64, Vec<f64>) {
    let (mut lo, mut hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() || !hi.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
        let pad = if lo == 0.0 || integer { 1.0 } else { 0.1 * lo.abs() };
        (lo, hi) = (lo - pad, hi + pad);
    }
    match scale {
        Scale::Log => {
            let (lo, hi) = (lo.floor(), hi.ceil());
            let step = ((hi - lo) / 8.0).ceil().max(1.0);
            let n = ((hi - lo) / step).round() as usize;
            (lo, hi, (0..=n).map(|k| lo + k as f64 * step).collect())
        }
        Scale::Linear => {
            let mut step = nice_step(hi - lo, 6.0);
            if integer {
                step = step.max(1.0).round();
            }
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
                2 => "100".into(),
                -1 => "0.1".into(),
                -2 => "0.01".into(),
                _ => format!("1e{e}"),
            }
        }
        Scale::Linear => {
            let a = t.abs();
            if a != 0.0 && !(1e-3..1e5).contains(&a) {
                return format!("{t:.1e}");
            }
            let s = format!("{t:.6}");
            let s = s.trim_end_matches('0').trim_end_matches('.');
            if s == "-0" { "0".into() } else { s.to_owned() }
        }
    }
}

/// Samples of `s` that the plot's scales can draw, in transformed units.
fn drawable<'a>(s: &'a Series, plot: &'a Plot) -> impl Iterator<Item = Option<(f64, f64)>> + 'a {
    s.x.iter()
        .zip(&s.y)
        .map(|(&x, &y)| Some((transform(x, plot.x_scale)?, transform(y, plot.y_scale)?)))
}

/// Renders `plot` as a standalone SVG document.
pub fn render(plot: &Plot) -> String {
    let scaled = || plot.series.iter().filter(|s| s.autoscale).flat_map(|s| drawable(s, plot));
    let xs = scaled().flatten().map(|(x, _)| x);
    let (mut x0, mut x1, xt) = axis(xs, plot.x_scale, plot.integer_x);
    // Room for markers on the border.
    let marked = plot.series.iter().any(|s| s.markers || s.line == Line::Markers);
    let pad = if marked { MARKER_PAD } else { 0.0 };
    (x0, x1) = (x0 - pad * (x1 - x0), x1 + pad * (x1 - x0));
    // A reference line joins the vertical range only when it is near the data (μ = 1 beside
    // μ ≈ 0.05 would flatten the curves; it is then off the plot and the title says why).
    let (dlo, dhi) = scaled()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, y)| (a.min(y), b.max(y)));
    let span = if dhi > dlo { dhi - dlo } else { 1.0 };
    let near = |v: &f64| !dlo.is_finite() || (*v >= dlo - span && *v <= dhi + span);
    let hl = plot.hlines.iter().filter_map(|h| transform(h.y, plot.y_scale)).filter(near);
    let ys = scaled().flatten().map(|(_, y)| y).chain(hl);
    let (mut y0, mut y1, yt) = axis(ys, plot.y_scale, false);
    (y0, y1) = (y0 - pad * (y1 - y0), y1 + pad * (y1 - y0));
    let pw = W - LEFT - RIGHT;
    let ph = H - TOP - BOTTOM;
    let px = |v: f64| LEFT + (v - x0) / (x1 - x0) * pw;
    let py = |v: f64| TOP + ph - (v - y0) / (y1 - y0) * ph;
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(o, "<title>{}</title>", escape(&plot.title));
    let _ = writeln!(o, r#"<rect x="0" y="0" width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<defs><clipPath id="plot-area"><rect x="{LEFT}" y="{TOP}" width="{pw}" height="{ph}"/></clipPath></defs>"#
    );
    let _ = writeln!(
        o,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="15" font-weight="bold">{}</text>"#,
        W / 2.0,
        escape(&plot.title)
    );
    // Minor grid lines at 2…9 × 10ᵏ when a log axis spans few decades.
    let minor = |lo: f64, hi: f64| -> Vec<f64> {
        if hi - lo > 6.0 {
            return Vec::new();
        }
        let decades = lo.floor() as i32..hi.ceil() as i32;
        decades
            .flat_map(|d| (2..10).map(move |m| f64::from(d) + f64::from(m).log10()))
            .filter(|v| *v > lo && *v < hi)
            .collect()
    };
    if plot.x_scale == Scale::Log {
        for t in minor(x0, x1) {
            let x = px(t);
            let _ = writeln!(
                o,
                r##"<line x1="{x:.2}" y1="{TOP}" x2="{x:.2}" y2="{:.2}" stroke="#f0f0f0"/>"##,
                TOP + ph
            );
        }
    }
    if plot.y_scale == Scale::Log {
        for t in minor(y0, y1) {
            let y = py(t);
            let _ = writeln!(
                o,
                r##"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#f0f0f0"/>"##,
                LEFT + pw
            );
        }
    }
    // Major grid and tick labels.
    for &t in &xt {
        let x = px(t);
        let _ = writeln!(
            o,
            r##"<line x1="{x:.2}" y1="{TOP}" x2="{x:.2}" y2="{:.2}" stroke="#d8d8d8"/>"##,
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
            r##"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#d8d8d8"/>"##,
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
        H - 14.0,
        escape(&plot.x_label)
    );
    let _ = writeln!(
        o,
        r#"<text x="18" y="{:.2}" text-anchor="middle" transform="rotate(-90 18 {:.2})">{}</text>"#,
        TOP + ph / 2.0,
        TOP + ph / 2.0,
        escape(&plot.y_label)
    );
    o.push_str("<g clip-path=\"url(#plot-area)\">\n");
    for h in &plot.hlines {
        if let Some(v) = transform(h.y, plot.y_scale) {
            let y = py(v);
            let _ = writeln!(
                o,
                r##"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#555555" stroke-width="1" stroke-dasharray="2 3"/>"##,
                LEFT + pw
            );
            let _ = writeln!(
                o,
                r##"<text x="{:.2}" y="{:.2}" text-anchor="end" fill="#555555">{}</text>"##,
                LEFT + pw - 4.0,
                y - 4.0,
                escape(&h.label)
            );
        }
    }
    // Curves, broken at non-finite or non-positive (log) samples.
    for (k, s) in plot.series.iter().enumerate() {
        let (color, dash) = style(k, s);
        let mut run: Vec<(f64, f64)> = Vec::new();
        let flush = |run: &mut Vec<(f64, f64)>, o: &mut String| {
            if run.len() > 1 && s.line != Line::Markers {
                let width = if s.bold { 3.2 } else { 1.8 };
                let points: Vec<String> = simplify(run, SIMPLIFY_PX)
                    .iter()
                    .map(|(x, y)| format!("{x:.2},{y:.2}"))
                    .collect();
                let _ = writeln!(
                    o,
                    r#"<polyline fill="none" stroke="{color}" stroke-width="{width}"{dash} points="{}"/>"#,
                    points.join(" ")
                );
            }
            run.clear();
        };
        for p in drawable(s, plot) {
            match p {
                Some((a, b)) => {
                    let (x, y) = (px(a), py(b));
                    run.push((x, y));
                    if s.markers || s.line == Line::Markers {
                        let _ = writeln!(
                            o,
                            r#"<circle cx="{x:.2}" cy="{y:.2}" r="3.5" fill="{color}"/>"#
                        );
                    }
                }
                None => flush(&mut run, &mut o),
            }
        }
        flush(&mut run, &mut o);
    }
    o.push_str("</g>\n");
    // The legend goes to the corner of the plot area that covers the fewest samples.
    let points: Vec<(f64, f64)> = plot
        .series
        .iter()
        .flat_map(|s| drawable(s, plot))
        .flatten()
        .map(|(a, b)| (px(a), py(b)))
        .collect();
    legend(&mut o, plot, pw, ph, &points);
    o.push_str("</svg>\n");
    o
}

/// Ramer–Douglas–Peucker simplification of a polyline (Douglas & Peucker, *Algorithms for
/// the reduction of the number of points required to represent a digitized line*, Cartographica
/// 10(2), 1973): keeps the points farther than `tol` (in pixels) from the chord of the points
/// kept around them, so the drawn curve moves by at most `tol`.
fn simplify(p: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    if p.len() < 3 {
        return p.to_vec();
    }
    let mut keep = vec![false; p.len()];
    keep[0] = true;
    keep[p.len() - 1] = true;
    let mut stack = vec![(0, p.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let ((x0, y0), (x1, y1)) = (p[a], p[b]);
        let (dx, dy) = (x1 - x0, y1 - y0);
        let len = dx.hypot(dy);
        let dist = |&(x, y): &(f64, f64)| {
            if len > 0.0 {
                ((x - x0) * dy - (y - y0) * dx).abs() / len
            } else {
                (x - x0).hypot(y - y0)
            }
        };
        let far = (a + 1..b).map(|k| (k, dist(&p[k]))).max_by(|u, v| u.1.total_cmp(&v.1));
        if let Some((k, d)) = far
            && d > tol
        {
            keep[k] = true;
            stack.push((a, k));
            stack.push((k, b));
        }
    }
    p.iter().zip(&keep).filter(|(_, k)| **k).map(|(q, _)| *q).collect()
}

/// Colour and dash attribute of series `s` at position `k`.
fn style(k: usize, s: &Series) -> (&'static str, &'static str) {
    let color = COLORS[s.color.unwrap_or(k) % COLORS.len()];
    let dash = match s.line {
        Line::Solid => "",
        Line::Dashed => r#" stroke-dasharray="7 4""#,
        Line::Dotted => r#" stroke-dasharray="1.5 3""#,
        Line::Markers => "",
    };
    (color, dash)
}

/// The legend: a framed box in the top-right corner of the plot area.
fn legend(o: &mut String, plot: &Plot, pw: f64, ph: f64, points: &[(f64, f64)]) {
    let n = plot.series.len();
    if n == 0 {
        return;
    }
    let shown = n.min(LEGEND_MAX);
    let rows = shown + usize::from(n > shown);
    let longest = plot.series.iter().take(shown).map(|s| s.label.chars().count()).max();
    let bw = 40.0 + 6.8 * longest.unwrap_or(4).max(6) as f64;
    let bh = 8.0 + 16.0 * rows as f64;
    let (right, bottom) = (LEFT + pw - bw - 8.0, TOP + ph - bh - 8.0);
    // Top right, bottom right, top left, bottom left: the first with the fewest samples.
    let corners =
        [(right, TOP + 8.0), (right, bottom), (LEFT + 8.0, TOP + 8.0), (LEFT + 8.0, bottom)];
    let covered = |(x, y): (f64, f64)| {
        points.iter().filter(|(a, b)| *a >= x && *a <= x + bw && *b >= y && *b <= y + bh).count()
    };
    let (bx, by) = corners.into_iter().min_by_key(|c| covered(*c)).unwrap_or(corners[0]);
    let _ = writeln!(
        o,
        r##"<rect x="{bx:.2}" y="{by:.2}" width="{bw:.2}" height="{bh:.2}" fill="white" fill-opacity="0.85" stroke="#999999"/>"##
    );
    for (k, s) in plot.series.iter().take(shown).enumerate() {
        let (color, dash) = style(k, s);
        let ly = by + 12.0 + 16.0 * k as f64;
        let lx = bx + 8.0;
        if s.line != Line::Markers {
            let _ = writeln!(
                o,
                r#"<line x1="{lx:.2}" y1="{ly:.2}" x2="{:.2}" y2="{ly:.2}" stroke="{color}" stroke-width="2"{dash}/>"#,
                lx + 24.0
            );
        }
        if s.markers || s.line == Line::Markers {
            let _ = writeln!(
                o,
                r#"<circle cx="{:.2}" cy="{ly:.2}" r="3.5" fill="{color}"/>"#,
                lx + 12.0
            );
        }
        let _ = writeln!(
            o,
            r#"<text x="{:.2}" y="{:.2}">{}</text>"#,
            lx + 30.0,
            ly + 4.0,
            escape(&s.label)
        );
    }
    if n > shown {
        let _ = writeln!(
            o,
            r#"<text x="{:.2}" y="{:.2}">… {} more</text>"#,
            bx + 38.0,
            by + 16.0 + 16.0 * shown as f64,
            n - shown
        );
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Checks that `s` is well-formed XML, loosely: tags balanced (or self-closed), no `<`
    /// inside a tag, no stray `>` in text, every `&` an entity. Returns the element names in
    /// document order.
    pub(crate) fn assert_well_formed(s: &str) -> Vec<String> {
        let mut stack: Vec<String> = Vec::new();
        let mut names = Vec::new();
        let mut rest = s;
        while let Some(i) = rest.find('<') {
            let j = rest[i..].find('>').map(|j| i + j);
            let Some(j) = j else { panic!("unclosed tag in {rest}") };
            let tag = &rest[i + 1..j];
            assert!(!tag.contains('<'), "`<` inside a tag: {tag}");
            assert_eq!(tag.matches('"').count() % 2, 0, "unbalanced quotes: {tag}");
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(stack.pop().as_deref(), Some(name.trim()), "mismatched </{name}>");
            } else if !tag.starts_with('?') && !tag.starts_with('!') {
                let name = tag.split_whitespace().next().unwrap_or("").trim_end_matches('/');
                names.push(name.to_owned());
                if !tag.ends_with('/') {
                    stack.push(name.to_owned());
                }
            }
            assert!(!rest[..i].contains('>'), "stray `>` in text: {}", &rest[..i]);
            rest = &rest[j + 1..];
        }
        assert!(stack.is_empty(), "unclosed elements: {stack:?}");
        for (at, _) in s.match_indices('&') {
            let ent = &s[at..s.len().min(at + 6)];
            assert!(
                ["&amp;", "&lt;", "&gt;", "&quot;"].iter().any(|e| ent.starts_with(e)),
                "raw & in {ent}"
            );
        }
        names
    }

    #[test]
    fn nice_ticks_and_log_decades() {
        let (lo, hi, t) = axis([0.03, 0.97].into_iter(), Scale::Linear, false);
        assert_eq!((lo, hi), (0.0, 1.0));
        assert_eq!(t.len(), 6);
        let (lo, hi, t) = axis([-1.3, 2.2].into_iter(), Scale::Log, false);
        assert_eq!((lo, hi), (-2.0, 3.0));
        assert_eq!(t, vec![-2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
        assert_eq!(tick_label(-1.0, Scale::Log), "0.1");
        assert_eq!(tick_label(0.5, Scale::Linear), "0.5");
        assert_eq!(tick_label(2e-5, Scale::Linear), "2.0e-5");
    }

    #[test]
    fn integer_axis_has_whole_ticks() {
        // Two iterations: a plain nice step would be 0.2.
        let (lo, hi, t) = axis([1.0, 2.0].into_iter(), Scale::Linear, true);
        assert!(t.iter().all(|v| v.fract() == 0.0), "{t:?}");
        assert!(lo <= 1.0 && hi >= 2.0);
        let (_, _, t) = axis([3.0].into_iter(), Scale::Linear, true);
        assert!(t.iter().all(|v| v.fract() == 0.0) && t.len() >= 2, "{t:?}");
    }

    #[test]
    fn renders_balanced_markup_with_one_polyline_per_trace() {
        let mut p = Plot::new("a < b & c", "t", "y", Scale::Linear, Scale::Linear);
        p.hlines.push(HLine { y: 1.0, label: "μ = 1".into() });
        p.series.push(Series::new("y1", vec![0.0, 1.0, 2.0], vec![0.0, 0.5, 0.9]));
        p.series.push(
            Series::new("y1 at 15 %", vec![0.0, 1.0, 2.0], vec![0.0, 0.7, 1e9])
                .with_line(Line::Dashed)
                .with_autoscale(false),
        );
        p.series.push(
            Series::new("ref", vec![0.0, 2.0], vec![1.0, 1.0])
                .with_line(Line::Dotted)
                .with_markers(),
        );
        let s = render(&p);
        assert!(s.starts_with("<svg") && s.ends_with("</svg>\n"));
        let names = assert_well_formed(&s);
        assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 3);
        assert_eq!(names.iter().filter(|n| *n == "circle").count(), 3, "2 markers + legend dot");
        assert!(s.contains("a &lt; b &amp; c"));
        assert!(s.contains(">y1 at 15 %</text>") && s.contains("stroke-dasharray=\"7 4\""));
        // The diverging trace is left out of the range: the top tick stays near 1, not 1e9.
        assert!(!s.contains(">1.0e9<") && s.contains(">1<"), "{s}");
    }

    #[test]
    fn log_axis_drops_nonpositive_and_nan_breaks_curves() {
        let mut p = Plot::new("t", "ω", "σ", Scale::Log, Scale::Linear);
        p.series.push(Series::new("y1", vec![0.0, 0.1, 1.0, 10.0], vec![1.0, 2.0, f64::NAN, 3.0]));
        // x = 0 is dropped on a log axis and the NaN breaks the curve: no polyline of ≥ 2
        // points spans the gap, so only the legend line remains for this series.
        let s = render(&p);
        assert_well_formed(&s);
        assert_eq!(s.matches("<polyline").count(), 0);
        assert!(!p.has_curve());
        assert!(s.contains(">y1</text>"));
    }

    #[test]
    fn minor_log_grid_stays_inside_the_plot() {
        let mut p = Plot::new("m", "x", "y", Scale::Linear, Scale::Log);
        p.series.push(Series::new("s", vec![1.0, 2.0], vec![0.98, 12.9]).with_markers());
        let s = render(&p);
        assert_well_formed(&s);
        let (top, bottom) = (TOP, H - BOTTOM);
        for line in s.lines().filter(|l| l.contains("stroke=\"#f0f0f0\"")) {
            let y: f64 = line
                .split("y1=\"")
                .nth(1)
                .and_then(|r| r.split('"').next())
                .unwrap()
                .parse()
                .unwrap();
            assert!((top..=bottom).contains(&y), "{line}");
        }
    }

    #[test]
    fn simplification_keeps_shape_within_tolerance() {
        // A straight line collapses to its ends; a corner survives.
        let line: Vec<(f64, f64)> = (0..100).map(|k| (k as f64, 2.0 * k as f64)).collect();
        assert_eq!(simplify(&line, 0.2), vec![(0.0, 0.0), (99.0, 198.0)]);
        let mut corner: Vec<(f64, f64)> = (0..50).map(|k| (k as f64, 0.0)).collect();
        corner.extend((0..50).map(|k| (49.0, k as f64)));
        let s = simplify(&corner, 0.2);
        assert!(s.contains(&(49.0, 0.0)) && s.len() <= 4, "{s:?}");
        // Every dropped point of a smooth curve is within the tolerance of the kept polyline.
        let curve: Vec<(f64, f64)> =
            (0..2000).map(|k| (k as f64 * 0.3, 100.0 * (k as f64 * 0.01).sin())).collect();
        let kept = simplify(&curve, 0.2);
        assert!(kept.len() < curve.len() / 4, "{} points kept", kept.len());
        for q in &curve {
            let seg = kept.windows(2).find(|w| w[0].0 <= q.0 && q.0 <= w[1].0).unwrap();
            let ((x0, y0), (x1, y1)) = (seg[0], seg[1]);
            let d =
                ((q.0 - x0) * (y1 - y0) - (q.1 - y0) * (x1 - x0)).abs() / (x1 - x0).hypot(y1 - y0);
            assert!(d <= 0.2 + 1e-12, "{q:?} is {d} px off");
        }
    }

    #[test]
    fn long_legends_are_cut() {
        let mut p = Plot::new("many", "x", "y", Scale::Linear, Scale::Linear);
        for k in 0..20 {
            p.series.push(Series::new(format!("s{k}"), vec![0.0, 1.0], vec![0.0, k as f64]));
        }
        let s = render(&p);
        assert_well_formed(&s);
        assert_eq!(s.matches("<polyline").count(), 20);
        assert!(s.contains("… 8 more") && !s.contains(">s12</text>"));
    }
}

//! The D-K iteration figures of `musyn` (Fig. 9 style): peak μ and γ per iteration, and the
//! μ upper bound over frequency of every iteration with the best one bold.

use serde_json::Value;

use super::super::data::{field, list, nums_at};
use super::super::md::num;
use super::super::svg::{Line, Plot, Scale, Series};
use super::{LOG_AXIS_RATIO, mu_one, spread};

/// Peak μ (and γ) per D-K iteration, Fig. 9 style.
pub(super) fn dk_peaks(name: &str, r: &Value) -> Plot {
    let hist = list(r, "history");
    let it: Vec<f64> = hist.iter().map(|h| field(h, "iteration")).collect();
    let title = format!("{name} — D-K iteration: peak μ {}", num(field(r, "mu_peak")));
    let mu: Vec<f64> = hist.iter().map(|h| field(h, "mu_peak")).collect();
    // A diverging iteration (μ far above the others) would flatten the rest on a linear axis.
    let y_scale =
        if spread(mu.iter().copied()) > LOG_AXIS_RATIO { Scale::Log } else { Scale::Linear };
    let mut p = Plot::new(title, "D-K iteration", "peak μ", Scale::Linear, y_scale);
    p.integer_x = true;
    p.hlines.push(mu_one());
    p.series.push(Series::new("μ peak", it.clone(), mu).with_markers());
    // γ bounds μ from above at the K-step's scalings; a badly scaled step can make it huge, so
    // it is drawn (clipped) without setting the range.
    p.series.push(
        Series::new("γ of the K-step", it, hist.iter().map(|h| field(h, "gamma")).collect())
            .with_line(Line::Dashed)
            .with_markers()
            .with_autoscale(false),
    );
    p
}

/// μ(ω) of every iteration (when the history carries the curves), else the best one.
pub(super) fn dk_curves(name: &str, r: &Value) -> Option<Plot> {
    let title = format!("{name} — μ upper bound over frequency per D-K iteration");
    let mut p = Plot::new(title, "frequency (rad/s)", "μ", Scale::Log, Scale::Linear);
    p.hlines.push(mu_one());
    let best = r.get("best_iteration").and_then(Value::as_u64);
    for (k, h) in list(r, "history").iter().enumerate() {
        let (w, mu) = (nums_at(h, "omega"), nums_at(h, "mu"));
        if w.is_empty() || mu.is_empty() {
            continue;
        }
        let i = h.get("iteration").and_then(Value::as_u64);
        let is_best = i.is_some() && i == best;
        let label = match i {
            Some(i) if is_best => format!("iteration {i} (best)"),
            Some(i) => format!("iteration {i}"),
            None => format!("iteration {}", k + 1),
        };
        let c = Series::new(label, w, mu);
        p.series.push(if is_best { c.with_bold() } else { c });
    }
    if p.series.is_empty() {
        let (w, mu) = (nums_at(r, "omega"), nums_at(r, "mu_curve"));
        let label = best.map_or("best iteration".into(), |b| format!("iteration {b} (best)"));
        p.series.push(Series::new(label, w, mu));
    }
    if spread(p.series.iter().flat_map(|s| s.y.iter().copied())) > LOG_AXIS_RATIO {
        p.y_scale = Scale::Log;
    }
    p.has_curve().then_some(p)
}

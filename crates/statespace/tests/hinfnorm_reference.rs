//! Reference values for the H∞ and H2 norms: `tests/data/hinfnorm.json`.
//!
//! Source: the file's `description`/`versions` fields — norms from SLICOT `AB13DD`/`AB13BD`
//! (slycot 0.7.1), a numpy Boyd–Balakrishnan–Bruinsma–Steinbuch implementation, a locally
//! refined frequency search, scipy's Lyapunov solver and Octave's `norm`. `hinf_norm` is the
//! largest `σ̄(G(jω))` actually attained at a frequency any of them found.
//!
//! Checks: H∞ norms within 1e-6 relative (the acceptance bound), the peak frequency
//! where the file marks it unique, `σ̄(G(j·peak)) = norm` always, and H2 norms within 1e-8
//! relative (`'inf'` must be reported as infinity).

use faer::c64;
use statespace::Ss;
use statespace::freq::evalfr;
use statespace::norm::{h2norm, hinfnorm};
use testkit::refdata::{load, mat, num};

fn sigma_max(sys: &Ss, w: f64) -> f64 {
    if w.is_infinite() {
        return sys.d().singular_values().unwrap().into_iter().fold(0.0, f64::max);
    }
    let g = evalfr(sys, c64::new(0.0, w)).unwrap();
    g.singular_values().unwrap().into_iter().fold(0.0, f64::max)
}

#[test]
fn hinfnorm_reference_cases() {
    let data = load("hinfnorm.json");
    let cases = data["cases"].as_array().expect("cases");
    assert!(!cases.is_empty());
    for case in cases {
        let name = case["name"].as_str().unwrap_or("?");
        let sys = Ss::new(mat(&case["A"]), mat(&case["B"]), mat(&case["C"]), mat(&case["D"]))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let want = num(&case["hinf_norm"]);
        let h = hinfnorm(&sys, 0.0).unwrap_or_else(|e| panic!("{name}: {e}"));
        let rel = (h.norm - want).abs() / want;
        assert!(rel <= 1e-6, "{name}: ‖G‖∞ = {} but reference {want} (rel. error {rel:e})", h.norm);
        assert!(h.lower <= h.upper, "{name}: bounds {} > {}", h.lower, h.upper);
        // The norm is attained at the returned frequency.
        let at_peak = sigma_max(&sys, h.peak_frequency);
        assert!(
            (at_peak - h.norm).abs() <= 1e-10 * h.norm,
            "{name}: σ̄ at ω = {} is {at_peak}, norm {}",
            h.peak_frequency,
            h.norm
        );
        if case["peak_freq_unique"].as_bool() == Some(true) {
            let w_ref = num(&case["peak_freq"]);
            if w_ref.is_infinite() {
                assert!(h.peak_frequency.is_infinite(), "{name}: peak {} vs ∞", h.peak_frequency);
            } else {
                assert!(
                    (h.peak_frequency - w_ref).abs() <= 1e-4 * w_ref.max(1e-2),
                    "{name}: peak frequency {} vs reference {w_ref}",
                    h.peak_frequency
                );
            }
        }
    }
}

#[test]
fn h2norm_reference_cases() {
    let data = load("hinfnorm.json");
    for case in data["cases"].as_array().expect("cases") {
        let name = case["name"].as_str().unwrap_or("?");
        let sys = Ss::new(mat(&case["A"]), mat(&case["B"]), mat(&case["C"]), mat(&case["D"]))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let want = num(&case["h2_norm"]);
        let h = h2norm(&sys).unwrap_or_else(|e| panic!("{name}: {e}"));
        if want.is_infinite() {
            assert!(h.norm.is_infinite(), "{name}: ‖G‖₂ = {} but reference ∞", h.norm);
        } else {
            let rel = (h.norm - want).abs() / want;
            assert!(
                rel <= 1e-8,
                "{name}: ‖G‖₂ = {} but reference {want} (rel. error {rel:e})",
                h.norm
            );
            assert!(h.residual < 1e-12, "{name}: residual {}", h.residual);
        }
    }
}

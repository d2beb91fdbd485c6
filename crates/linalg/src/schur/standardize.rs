//! Schur factorisation of a real 2×2 block in standard form,
//! $$\begin{pmatrix} a & b \\ c & d \end{pmatrix}
//!   = \begin{pmatrix} c_s & -s_n \\ s_n & c_s \end{pmatrix}
//!     \begin{pmatrix} a' & b' \\ c' & d' \end{pmatrix}
//!     \begin{pmatrix} c_s & s_n \\ -s_n & c_s \end{pmatrix},$$
//! where either `c' = 0` (two real eigenvalues `a'`, `d'`) or `a' = d'` and `b'c' < 0`
//! (complex pair `a' ± i·√(−b'c')`).
//!
//! Method: the rotation that makes the diagonal equal is obtained from `tan 2θ = (a−d)/(b+c)`;
//! if the equal-diagonal form has `b'c' ≥ 0` the eigenvalues are real and a second rotation
//! triangularises it. When the discriminant is clearly positive the triangularising rotation
//! is computed directly from an eigenvector, which is more accurate. This is the method of
//! LAPACK `dlanv2` (Anderson et al., *LAPACK Users' Guide*, 3rd ed., 1999), described in
//! Bai & Demmel, "On swapping diagonal blocks in real Schur form", *Linear Algebra Appl.*
//! 186 (1993), §2.

use crate::tol;

/// Result of standardising a real 2×2 block.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Standard2x2 {
    /// The standardised block `[[a, b], [c, d]]` (row-major).
    pub(crate) block: [[f64; 2]; 2],
    /// Cosine of the rotation.
    pub(crate) cs: f64,
    /// Sine of the rotation.
    pub(crate) sn: f64,
}

fn sign(x: f64, of: f64) -> f64 {
    if of.is_sign_negative() { -x.abs() } else { x.abs() }
}

/// Standardises `[[a, b], [c, d]]`; see the module documentation for the form.
pub(crate) fn standardize_2x2(a: f64, b: f64, c: f64, d: f64) -> Standard2x2 {
    let (mut a, mut b, mut c, mut d) = (a, b, c, d);
    let (mut cs, mut sn) = (1.0, 0.0);
    if c == 0.0 {
        // Already upper triangular.
    } else if b == 0.0 {
        // Swap rows and columns: the rotation by 90°.
        cs = 0.0;
        sn = 1.0;
        std::mem::swap(&mut a, &mut d);
        b = -c;
        c = 0.0;
    } else if a - d == 0.0 && b.is_sign_negative() != c.is_sign_negative() {
        // Already standard: equal diagonal, complex pair.
    } else {
        let temp = a - d;
        let p = 0.5 * temp;
        let bcmax = b.abs().max(c.abs());
        let bcmis = b.abs().min(c.abs()) * sign(1.0, b) * sign(1.0, c);
        let scale = p.abs().max(bcmax);
        let z = (p / scale) * p + (bcmax / scale) * bcmis;
        if z >= tol::SCHUR_STANDARD_SPLIT {
            // Real, well-separated eigenvalues: rotate onto an eigenvector.
            let z = p + sign(scale.sqrt() * z.sqrt(), p);
            a = d + z;
            d -= (bcmax / z) * bcmis;
            let tau = c.hypot(z);
            cs = z / tau;
            sn = c / tau;
            b -= c;
            c = 0.0;
        } else {
            // Complex or (nearly) equal real eigenvalues: equalise the diagonal.
            let sigma = b + c;
            let tau = sigma.hypot(temp);
            cs = (0.5 * (1.0 + sigma.abs() / tau)).sqrt();
            sn = -(p / (tau * cs)) * sign(1.0, sigma);
            // [aa bb; cc dd] = [a b; c d] [cs -sn; sn cs]
            let aa = a * cs + b * sn;
            let bb = -a * sn + b * cs;
            let cc = c * cs + d * sn;
            let dd = -c * sn + d * cs;
            // [a b; c d] = [cs sn; -sn cs] [aa bb; cc dd]
            a = aa * cs + cc * sn;
            b = bb * cs + dd * sn;
            c = -aa * sn + cc * cs;
            d = -bb * sn + dd * cs;
            let mid = 0.5 * (a + d);
            a = mid;
            d = mid;
            if c != 0.0 {
                if b != 0.0 {
                    if b.is_sign_negative() == c.is_sign_negative() {
                        // Real eigenvalues mid ± √(bc): triangularise.
                        let sab = b.abs().sqrt();
                        let sac = c.abs().sqrt();
                        let p = sign(sab * sac, c);
                        let tau = 1.0 / (b + c).abs().sqrt();
                        a = mid + p;
                        d = mid - p;
                        b -= c;
                        c = 0.0;
                        let cs1 = sab * tau;
                        let sn1 = sac * tau;
                        let t = cs * cs1 - sn * sn1;
                        sn = cs * sn1 + sn * cs1;
                        cs = t;
                    }
                } else {
                    b = -c;
                    c = 0.0;
                    let t = cs;
                    cs = -sn;
                    sn = t;
                }
            }
        }
    }
    Standard2x2 { block: [[a, b], [c, d]], cs, sn }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn check(a: f64, b: f64, c: f64, d: f64) {
        let s = standardize_2x2(a, b, c, d);
        let [[a2, b2], [c2, d2]] = s.block;
        let (cs, sn) = (s.cs, s.sn);
        assert!((cs * cs + sn * sn - 1.0).abs() < 1e-14);
        // R [a2 b2; c2 d2] Rᵀ with R = [cs -sn; sn cs].
        let m00 = cs * a2 - sn * c2;
        let m01 = cs * b2 - sn * d2;
        let m10 = sn * a2 + cs * c2;
        let m11 = sn * b2 + cs * d2;
        let r00 = m00 * cs - m01 * sn;
        let r01 = m00 * sn + m01 * cs;
        let r10 = m10 * cs - m11 * sn;
        let r11 = m10 * sn + m11 * cs;
        let scale = a.abs().max(b.abs()).max(c.abs()).max(d.abs()).max(1e-300);
        for (x, y) in [(r00, a), (r01, b), (r10, c), (r11, d)] {
            assert!((x - y).abs() <= 1e-14 * scale, "reconstruction {x} vs {y}");
        }
        if c2 != 0.0 {
            assert_eq!(a2, d2);
            assert!(b2 * c2 < 0.0, "standard block must have b·c < 0: {b2} {c2}");
        }
    }

    #[test]
    fn special_cases() {
        check(1.0, 2.0, 0.0, 3.0);
        check(1.0, 0.0, 2.0, 3.0);
        check(1.0, 2.0, -3.0, 1.0);
        check(1.0, 2.0, 3.0, 1.0); // equal diagonal, real eigenvalues 1 ± √6
        check(1.0, 1.0, 1e-20, 1.0); // nearly defective
        check(0.0, 0.0, 0.0, 0.0);
        check(2.0, -1.0, 1.0, 0.0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn random_blocks(a in -1.0f64..1.0, b in -1.0f64..1.0, c in -1.0f64..1.0, d in -1.0f64..1.0) {
            check(a, b, c, d);
        }
    }
}

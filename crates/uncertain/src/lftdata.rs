//! Taking an uncertain system apart and putting values back:
//! * [`lftdata`] — the (M, Δ-structure) pair with the atom ↔ block map (MATLAB `lftdata`);
//! * [`usubs`] — substitute values for some or all atoms (MATLAB `usubs`), by closing their
//!   channels with the upper LFT $F_u(M, \Delta_{\text{sub}})$ of [`statespace::lft_upper`];
//! * [`usample`] — seeded random samples in the uncertainty set (MATLAB `usample`).
//!
//! Random numbers come from splitmix64 (Steele, Lea & Flood, "Fast splittable pseudorandom
//! number generators", OOPSLA 2014), so samples are reproducible from the seed on every
//! platform and need no dependency.

use crate::atom::{Atom, AtomKind};
use crate::error::{Result, UncertainError};
use crate::tol::USAMPLE_CORNER_SPREAD;
use crate::uss::{Occurrence, Uss};
use dscale::BlockStructure;
use faer::Mat;
use statespace::interconnect::{append, select};
use statespace::{Ss, Time};

/// Where one atom sits in Δ.
#[derive(Debug, Clone, PartialEq)]
pub struct AtomInfo {
    /// The atom (name, kind, range).
    pub atom: Atom,
    /// Repetitions (size of δ·I_k, or number of copies of a dynamic block).
    pub reps: usize,
    /// Index of its (first) block in the [`BlockStructure`].
    pub block: usize,
    /// Offset of its rows in Δ (= of its channels among M's inputs).
    pub row_offset: usize,
    /// Offset of its columns in Δ (= of its channels among M's outputs).
    pub col_offset: usize,
}

/// The LFT data of an uncertain system: `sys = F_u(m, Δ)` with Δ in `structure`.
#[derive(Debug, Clone, PartialEq)]
pub struct LftData {
    /// M with inputs `(d, u)` and outputs `(e, y)`; `d = Δ e`.
    pub m: Ss,
    /// The block structure of the normalised Δ (MATLAB `mussv` conventions).
    pub structure: BlockStructure,
    /// One entry per atom, in Δ order.
    pub atoms: Vec<AtomInfo>,
}

/// The (M, Δ) decomposition of an uncertain system (MATLAB `lftdata`).
///
/// # Errors
/// [`UncertainError::Dscale`] only if the structure cannot be built (never for a valid `Uss`).
pub fn lftdata(u: &Uss) -> Result<LftData> {
    let mut atoms = Vec::with_capacity(u.atoms().len());
    let (mut block, mut r, mut c) = (0, 0, 0);
    for o in u.atoms() {
        atoms.push(AtomInfo {
            atom: o.atom.clone(),
            reps: o.reps,
            block,
            row_offset: r,
            col_offset: c,
        });
        block += o.atom.blocks(o.reps).len();
        r += o.delta_rows();
        c += o.delta_cols();
    }
    Ok(LftData { m: u.lft_matrix().clone(), structure: u.structure()?, atoms })
}

/// A value to substitute for an atom.
#[derive(Debug, Clone, PartialEq)]
pub enum AtomValue {
    /// The nominal value (δ = 0, Δ = 0).
    Nominal,
    /// The normalised δ of a real or complex atom: ±1 are the ends of the range (any real
    /// number is accepted; |δ| > 1 lies outside the stated range).
    Normalized(f64),
    /// δ in percent of the range: `Percent(50.0)` is `Normalized(0.5)`.
    Percent(f64),
    /// A value in the atom's own units (a ureal's parameter value; a real value of a
    /// ucomplex).
    Real(f64),
    /// Dynamics in the atom's own units for an ultidyn: Δ(s), rows×cols, in the set when
    /// ‖Δ‖∞ ≤ bound.
    Dynamics(Box<Ss>),
}

fn bad_value(name: &str, problem: impl Into<String>) -> UncertainError {
    UncertainError::BadValue { name: name.to_string(), problem: problem.into() }
}

/// The normalised Δ part of one occurrence for a value, as a system with `delta_rows`
/// outputs and `delta_cols` inputs.
fn delta_block(o: &Occurrence, v: &AtomValue, time: Time) -> Result<Ss> {
    let name = o.atom.name();
    let scalar = |d: f64| -> Result<Ss> {
        if !d.is_finite() {
            return Err(bad_value(name, format!("normalised value {d} is not finite")));
        }
        let k = o.reps;
        Ok(Ss::gain(Mat::from_fn(k, k, |i, j| if i == j { d } else { 0.0 })))
    };
    match (o.atom.kind(), v) {
        (_, AtomValue::Nominal) => Ok(Ss::gain(Mat::zeros(o.delta_rows(), o.delta_cols()))),
        (AtomKind::Dynamics { rows, cols, bound, .. }, AtomValue::Dynamics(sys)) => {
            let (rows, cols, bound) = (*rows, *cols, *bound);
            if sys.noutputs() != rows || sys.ninputs() != cols {
                return Err(bad_value(
                    name,
                    format!(
                        "dynamics are {}×{} but the atom is {rows}×{cols}",
                        sys.noutputs(),
                        sys.ninputs()
                    ),
                ));
            }
            time.check_same(sys.time())
                .or_else(|e| if sys.nstates() == 0 { Ok(time) } else { Err(e) })?;
            let scaled = statespace::interconnect::scale(sys, 1.0 / bound)?;
            let copies: Vec<&Ss> = std::iter::repeat_n(&scaled, o.reps).collect();
            Ok(append(&copies)?)
        }
        (AtomKind::Dynamics { .. }, other) => Err(bad_value(
            name,
            format!("an ultidyn takes Nominal or Dynamics values, not {other:?}"),
        )),
        (_, AtomValue::Normalized(d)) => scalar(*d),
        (_, AtomValue::Percent(p)) => scalar(p / 100.0),
        (_, AtomValue::Real(x)) => {
            if !x.is_finite() {
                return Err(bad_value(name, format!("value {x} is not finite")));
            }
            let d = o.atom.normalize(*x).ok_or_else(|| {
                bad_value(name, format!("value {x} is not reached by the atom's range map"))
            })?;
            scalar(d)
        }
        (_, AtomValue::Dynamics(_)) => {
            Err(bad_value(name, "a real or complex parameter takes a number, not dynamics"))
        }
    }
}

/// Substitutes values for atoms (MATLAB `usubs`); atoms not named stay uncertain.
///
/// $$ F_u(M, \Delta) \to F_u\bigl(F_u(M_{\text{perm}}, \Delta_{\text{sub}}), \Delta_{\text{rest}}\bigr) $$
///
/// # Arguments
/// * `u` — the uncertain system.
/// * `values` — `(atom name, value)` pairs; every name must be an atom of `u`.
///
/// # Errors
/// * [`UncertainError::UnknownAtom`] for a name that is not an atom of `u`.
/// * [`UncertainError::BadValue`] for a value of the wrong kind, size or time domain, or
///   non-finite.
/// * [`UncertainError::Ss`] (`IllPosed`) when the substituted value makes the LFT ill posed
///   (`I − M₁₁Δ` singular, e.g. a bilinear ureal at its pole).
///
/// # Example
/// ```
/// use uncertain::{AtomValue, Range, ureal, usubs};
/// let a = ureal("a", 1.0, Range::PlusMinus(0.5))?;
/// let a2 = a.times(&a)?; // a² with a repeated 2×2 block
/// let x = usubs(&a2, &[("a", AtomValue::Percent(-100.0))])?.to_ss()?; // a = 0.5
/// assert!((x.d()[(0, 0)] - 0.25).abs() < 1e-15);
/// # Ok::<(), uncertain::UncertainError>(())
/// ```
pub fn usubs(u: &Uss, values: &[(&str, AtomValue)]) -> Result<Uss> {
    let known = || u.atoms().iter().map(|o| o.atom.name().to_string()).collect::<Vec<_>>();
    for (name, _) in values {
        if u.atom(name).is_none() {
            return Err(UncertainError::UnknownAtom {
                name: (*name).to_string(),
                known: known().join(", "),
            });
        }
    }
    let m = u.lft_matrix();
    let (mut sub_in, mut sub_out, mut rest_in, mut rest_out) = (vec![], vec![], vec![], vec![]);
    let (mut blocks, mut rest) = (Vec::new(), Vec::new());
    let (mut r, mut c) = (0, 0);
    for o in u.atoms() {
        let (dr, dc) = (o.delta_rows(), o.delta_cols());
        match values.iter().rev().find(|(n, _)| *n == o.atom.name()) {
            Some((_, v)) => {
                blocks.push(delta_block(o, v, m.time())?);
                sub_in.extend(r..r + dr);
                sub_out.extend(c..c + dc);
            }
            None => {
                rest.push(o.clone());
                rest_in.extend(r..r + dr);
                rest_out.extend(c..c + dc);
            }
        }
        r += dr;
        c += dc;
    }
    if blocks.is_empty() {
        return Ok(u.clone());
    }
    let inputs: Vec<usize> = sub_in.into_iter().chain(rest_in).chain(r..m.ninputs()).collect();
    let outputs: Vec<usize> = sub_out.into_iter().chain(rest_out).chain(c..m.noutputs()).collect();
    let mp = select(m, &outputs, &inputs)?;
    let refs: Vec<&Ss> = blocks.iter().collect();
    let delta = append(&refs)?;
    let closed = statespace::lft_upper(&delta, &mp)?;
    Uss::from_parts(closed, rest)
}

/// splitmix64: a 64-bit generator with full period and good equidistribution.
pub(crate) struct SplitMix64(u64);

impl SplitMix64 {
    pub(crate) fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    pub(crate) fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−1, 1).
    pub(crate) fn symmetric(&mut self) -> f64 {
        2.0 * self.uniform() - 1.0
    }
}

/// Random values for every atom, `n` samples, reproducible from `seed`:
/// * ureal: δ uniform in [−1, 1] (the parameter then follows the atom's map);
/// * ucomplex: δ uniform in [−1, 1] on the *real* diameter of the disc (the models are real);
/// * ultidyn: `bound · N · g(s)` with N rows×cols random, ‖N‖_F uniform in [0, 1] (so
///   σ̄(N) ≤ 1), and g either 1 or a first-order all-pass `(α − s)/(α + s)` (α log-uniform in
///   [1/`USAMPLE_CORNER_SPREAD`, `USAMPLE_CORNER_SPREAD`] rad/s); g = 1 in discrete time.
///   Every sample satisfies ‖Δ‖∞ ≤ bound.
pub fn sample_values(u: &Uss, n: usize, seed: u64) -> Vec<Vec<(String, AtomValue)>> {
    let mut rng = SplitMix64::new(seed);
    let time = u.lft_matrix().time();
    (0..n)
        .map(|_| {
            u.atoms()
                .iter()
                .map(|o| (o.atom.name().to_string(), sample_atom(&o.atom, time, &mut rng)))
                .collect()
        })
        .collect()
}

fn sample_atom(atom: &Atom, time: Time, rng: &mut SplitMix64) -> AtomValue {
    match atom.kind() {
        AtomKind::Real { .. } | AtomKind::Complex { .. } => AtomValue::Normalized(rng.symmetric()),
        AtomKind::Dynamics { rows, cols, bound, .. } => {
            let (r, c) = (*rows, *cols);
            let mut nmat = Mat::from_fn(r, c, |_, _| rng.symmetric());
            let f = nmat.norm_l2();
            let rho = rng.uniform();
            let scale = if f > 0.0 { bound * rho / f } else { 0.0 };
            nmat *= faer::Scale(scale);
            let allpass = !time.is_discrete() && rng.uniform() < 0.5;
            if allpass {
                let spread = USAMPLE_CORNER_SPREAD.ln();
                let alpha = (spread * rng.symmetric()).exp();
                // (α − s)/(α + s)·N = −N + 2α N/(s + α): states r, x' = −αx + N u.
                let a = Mat::from_fn(r, r, |i, j| if i == j { -alpha } else { 0.0 });
                let b = nmat.clone();
                let cc = Mat::from_fn(r, r, |i, j| if i == j { 2.0 * alpha } else { 0.0 });
                let d = -nmat;
                match Ss::with_time(a, b, cc, d, time) {
                    Ok(s) => AtomValue::Dynamics(Box::new(s)),
                    Err(_) => AtomValue::Nominal,
                }
            } else {
                AtomValue::Dynamics(Box::new(Ss::gain(nmat)))
            }
        }
    }
}

/// `n` random certain systems from the uncertainty set, reproducible from `seed` (MATLAB
/// `usample`); see [`sample_values`] for the distribution.
///
/// # Errors
/// As [`usubs`] (a sample can make a bilinear LFT ill posed only outside the stated range,
/// so in practice none).
pub fn usample(u: &Uss, n: usize, seed: u64) -> Result<Vec<Ss>> {
    sample_values(u, n, seed)
        .into_iter()
        .map(|vals| {
            let refs: Vec<(&str, AtomValue)> =
                vals.iter().map(|(n, v)| (n.as_str(), v.clone())).collect();
            usubs(u, &refs)?.to_ss()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Range, ultidyn, ureal};
    use faer::mat;

    #[test]
    fn lftdata_maps_atoms_to_blocks() {
        let a = ureal("a", 1.0, Range::PlusMinus(0.5)).unwrap();
        let d = ultidyn("D", 2, 1, 0.3).unwrap();
        let k = Uss::constant(mat![[1.0], [2.0]]);
        let x = a.times(&a).unwrap().times(&Uss::constant(mat![[1.0, 1.0]])).unwrap();
        let y = x.times(&d.plus(&k).unwrap()).unwrap();
        let data = lftdata(&y).unwrap();
        assert_eq!(data.atoms.len(), 2);
        assert_eq!(data.atoms[0].atom.name(), "a");
        assert_eq!(data.atoms[0].reps, 2);
        assert_eq!(data.atoms[1].block, 1);
        assert_eq!((data.atoms[1].row_offset, data.atoms[1].col_offset), (2, 2));
        assert_eq!(data.structure.delta_rows(), 4);
        assert_eq!(data.structure.delta_cols(), 3);
        assert_eq!(data.m.ninputs(), 5);
    }

    #[test]
    fn usubs_errors_name_the_problem() {
        let a = ureal("a", 1.0, Range::PlusMinus(0.5)).unwrap();
        let e = usubs(&a, &[("b", AtomValue::Nominal)]).unwrap_err();
        assert!(e.to_string().contains("`b`") && e.to_string().contains("a"));
        assert!(usubs(&a, &[("a", AtomValue::Real(f64::NAN))]).is_err());
        assert!(usubs(&a, &[("a", AtomValue::Dynamics(Box::new(Ss::gain(mat![[1.0]]))))]).is_err());
        let d = ultidyn("D", 2, 1, 1.0).unwrap();
        assert!(usubs(&d, &[("D", AtomValue::Dynamics(Box::new(Ss::gain(mat![[1.0]]))))]).is_err());
        assert!(usubs(&d, &[("D", AtomValue::Real(0.1))]).is_err());
    }

    #[test]
    fn weighted_dynamics_substitute_through_the_weight() {
        // W(s) = 1/(s + 2), bound 0.5: substituting Δ = 0.4 gives 0.4·W (own units), and the
        // nominal is 0.
        let w = Ss::new(mat![[-2.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let d = crate::ultidyn_weighted("D", 1, 1, 0.5, &w).unwrap();
        assert_eq!(d.nstates(), 1);
        let s = usubs(&d, &[("D", AtomValue::Dynamics(Box::new(Ss::gain(mat![[0.4]]))))])
            .unwrap()
            .to_ss()
            .unwrap();
        let g = statespace::freq::evalfr(&s, faer::c64::new(0.0, 1.0)).unwrap()[(0, 0)];
        let expect = faer::c64::new(0.4, 0.0) / faer::c64::new(2.0, 1.0);
        assert!((g - expect).norm() < 1e-14);
        let n = d.nominal().unwrap();
        assert!(
            statespace::freq::evalfr(&n, faer::c64::new(0.0, 1.0)).unwrap()[(0, 0)].norm() < 1e-15
        );
        // A 2×1 block with a SISO weight replicates it per row.
        let d2 = crate::ultidyn_weighted("E", 2, 1, 1.0, &w).unwrap();
        assert_eq!((d2.nstates(), d2.noutputs(), d2.ninputs()), (2, 2, 1));
        // minreal keeps the map (the weight states are minimal here).
        assert_eq!(d2.minreal(0.0).unwrap().nstates(), 2);
    }

    #[test]
    fn usample_is_seeded_and_inside_the_set() {
        let a = ureal("a", 1.0, Range::Interval(0.5, 3.0)).unwrap();
        let d = ultidyn("D", 1, 1, 0.5).unwrap();
        let s = a.plus(&d).unwrap();
        let x = usample(&s, 8, 7).unwrap();
        let y = usample(&s, 8, 7).unwrap();
        assert_eq!(x, y);
        assert_ne!(x, usample(&s, 8, 8).unwrap());
        for sys in &x {
            let g = statespace::freq::evalfr(sys, faer::c64::new(0.0, 0.0)).unwrap()[(0, 0)].re;
            // a ∈ [0.5, 3], |Δ(0)| ≤ 0.5.
            assert!((0.0..=3.5).contains(&g), "{g}");
        }
    }
}

//! The uncertain system `Uss`: an upper LFT $F_u(M, \Delta)$ of a certain system M and the
//! block-diagonal normalised perturbation Δ of its atoms,
//! $$ \begin{bmatrix} e \\ y \end{bmatrix} = M \begin{bmatrix} d \\ u \end{bmatrix},\quad
//!    d = \Delta e,\qquad y = F_u(M,\Delta)\,u
//!    = \bigl(M_{22} + M_{21}\Delta(I - M_{11}\Delta)^{-1}M_{12}\bigr)u, $$
//! with Δ = diag(δ₁ I_{k₁}, …, Δ̂_j, …) in the order of [`Uss::atoms`].
//!
//! Invariants: M's first `Σ rᵢ` inputs are the outputs d of Δ and its first `Σ cᵢ` outputs are
//! the inputs e of Δ, block by block in atom order; every atom name appears once (occurrences
//! of one atom are merged into one repeated block by [`Uss::from_parts`]).
//!
//! An uncertain *matrix* is a `Uss` whose M has no states ([`Umat`]).

use crate::atom::{Atom, Range};
use crate::error::{Result, UncertainError};
use dscale::{Block, BlockStructure};
use faer::Mat;
use statespace::Ss;
use statespace::interconnect::select;

/// An uncertain matrix: a [`Uss`] without states.
pub type Umat = Uss;

/// One atom of an uncertain system and how many times it is repeated in Δ.
#[derive(Debug, Clone, PartialEq)]
pub struct Occurrence {
    /// The atom.
    pub atom: Atom,
    /// Repetitions: the size k of δ·I_k for scalar atoms, the number of copies for dynamics.
    pub reps: usize,
}

impl Occurrence {
    /// Rows of the atom's part of Δ (inputs of M it drives).
    pub fn delta_rows(&self) -> usize {
        self.reps * self.atom.rows()
    }

    /// Columns of the atom's part of Δ (outputs of M that drive it).
    pub fn delta_cols(&self) -> usize {
        self.reps * self.atom.cols()
    }
}

/// An uncertain LTI system (or matrix) as an upper LFT of its atoms.
#[derive(Debug, Clone, PartialEq)]
pub struct Uss {
    m: Ss,
    atoms: Vec<Occurrence>,
}

impl Uss {
    /// A certain system (no atoms).
    pub fn certain(sys: Ss) -> Uss {
        Uss { m: sys, atoms: Vec::new() }
    }

    /// A certain static matrix.
    pub fn constant(d: Mat<f64>) -> Uss {
        Uss::certain(Ss::gain(d))
    }

    /// The uncertain system of one atom (1×1 for scalars, rows×cols for dynamics).
    ///
    /// # Errors
    /// [`UncertainError::Ss`] if the weight's realization cannot be assembled.
    pub fn from_atom(atom: Atom) -> Result<Uss> {
        let m = atom.lft()?;
        Ok(Uss { m, atoms: vec![Occurrence { atom, reps: 1 }] })
    }

    /// An uncertain system from an LFT M and its occurrences in Δ order, merging repeated
    /// atoms (same name) into one block: the channels of all occurrences of one atom are
    /// moved next to each other, in the order of first appearance, and their repetitions add.
    ///
    /// # Errors
    /// * [`UncertainError::AtomConflict`] when two different atoms share a name.
    /// * [`UncertainError::Dimension`] when M has fewer channels than the atoms need.
    pub fn from_parts(m: Ss, occurrences: Vec<Occurrence>) -> Result<Uss> {
        let need_in: usize = occurrences.iter().map(Occurrence::delta_rows).sum();
        let need_out: usize = occurrences.iter().map(Occurrence::delta_cols).sum();
        if m.ninputs() < need_in || m.noutputs() < need_out {
            return Err(UncertainError::Dimension {
                op: "Uss::from_parts",
                detail: format!(
                    "the atoms need {need_in} inputs and {need_out} outputs of M, but M is {}×{}",
                    m.noutputs(),
                    m.ninputs()
                ),
            });
        }
        // Group by name in order of first appearance.
        let mut groups: Vec<(Occurrence, Vec<usize>)> = Vec::new();
        for (i, occ) in occurrences.iter().enumerate() {
            match groups.iter_mut().find(|(g, _)| g.atom.name() == occ.atom.name()) {
                Some((g, members)) => {
                    if !g.atom.same_as(&occ.atom) {
                        return Err(UncertainError::AtomConflict {
                            name: occ.atom.name().to_string(),
                            first: g.atom.to_string(),
                            second: occ.atom.to_string(),
                        });
                    }
                    g.reps += occ.reps;
                    members.push(i);
                }
                None => groups.push((occ.clone(), vec![i])),
            }
        }
        if groups.len() == occurrences.len() {
            return Ok(Uss { m, atoms: occurrences });
        }
        let (mut in_off, mut out_off) = (Vec::new(), Vec::new());
        let (mut r, mut c) = (0, 0);
        for occ in &occurrences {
            in_off.push(r);
            out_off.push(c);
            r += occ.delta_rows();
            c += occ.delta_cols();
        }
        let mut inputs = Vec::with_capacity(m.ninputs());
        let mut outputs = Vec::with_capacity(m.noutputs());
        for (_, members) in &groups {
            for &i in members {
                inputs.extend(in_off[i]..in_off[i] + occurrences[i].delta_rows());
                outputs.extend(out_off[i]..out_off[i] + occurrences[i].delta_cols());
            }
        }
        inputs.extend(r..m.ninputs());
        outputs.extend(c..m.noutputs());
        let m = select(&m, &outputs, &inputs)?;
        Ok(Uss { m, atoms: groups.into_iter().map(|(g, _)| g).collect() })
    }

    /// The LFT M: inputs `(d, u)`, outputs `(e, y)` (see the module documentation).
    pub fn lft_matrix(&self) -> &Ss {
        &self.m
    }

    /// The atoms in Δ order, with their repetitions.
    pub fn atoms(&self) -> &[Occurrence] {
        &self.atoms
    }

    /// The atom named `name`, if any.
    pub fn atom(&self, name: &str) -> Option<&Occurrence> {
        self.atoms.iter().find(|o| o.atom.name() == name)
    }

    /// Rows of Δ (Σ rᵢ): the number of M's inputs that Δ drives.
    pub fn delta_rows(&self) -> usize {
        self.atoms.iter().map(Occurrence::delta_rows).sum()
    }

    /// Columns of Δ (Σ cᵢ): the number of M's outputs that drive Δ.
    pub fn delta_cols(&self) -> usize {
        self.atoms.iter().map(Occurrence::delta_cols).sum()
    }

    /// External inputs u.
    pub fn ninputs(&self) -> usize {
        self.m.ninputs() - self.delta_rows()
    }

    /// External outputs y.
    pub fn noutputs(&self) -> usize {
        self.m.noutputs() - self.delta_cols()
    }

    /// States of M (the nominal system's states plus those of weights).
    pub fn nstates(&self) -> usize {
        self.m.nstates()
    }

    /// `true` when M has no states (an uncertain matrix).
    pub fn is_static(&self) -> bool {
        self.m.nstates() == 0
    }

    /// `true` when there is no uncertainty.
    pub fn is_certain(&self) -> bool {
        self.atoms.is_empty()
    }

    /// The μ block structure of Δ, blocks in atom order.
    ///
    /// # Errors
    /// None in practice (every block has nonzero size); [`UncertainError::Dscale`] otherwise.
    pub fn structure(&self) -> Result<BlockStructure> {
        let blocks: Vec<Block> = self.atoms.iter().flat_map(|o| o.atom.blocks(o.reps)).collect();
        Ok(BlockStructure::new(blocks)?)
    }

    /// The nominal system F_u(M, 0) = M₂₂ (all atoms at their nominal values).
    ///
    /// # Errors
    /// [`UncertainError::Ss`] only if selecting the channels fails (never for a valid `Uss`).
    pub fn nominal(&self) -> Result<Ss> {
        let (r, c) = (self.delta_rows(), self.delta_cols());
        let outputs: Vec<usize> = (c..self.m.noutputs()).collect();
        let inputs: Vec<usize> = (r..self.m.ninputs()).collect();
        Ok(select(&self.m, &outputs, &inputs)?)
    }

    /// The certain system, when there is no atom left (e.g. after [`crate::usubs`]).
    ///
    /// # Errors
    /// [`UncertainError::InvalidArgument`] naming the atoms that remain.
    pub fn to_ss(&self) -> Result<Ss> {
        if !self.atoms.is_empty() {
            let names: Vec<&str> = self.atoms.iter().map(|o| o.atom.name()).collect();
            return Err(UncertainError::InvalidArgument(format!(
                "the system is still uncertain in {}",
                names.join(", ")
            )));
        }
        Ok(self.m.clone())
    }

    /// Removes uncontrollable and unobservable states of M (statespace `minreal`, tolerance
    /// `tol`, `0.0` → its default). The LFT is unchanged as an input–output map of M, so
    /// F_u(M, Δ) is unchanged for every Δ. Δ channels are not reduced.
    ///
    /// # Errors
    /// As [`statespace::minreal()`].
    pub fn minreal(&self, tol: f64) -> Result<Uss> {
        let m = statespace::minreal(&self.m, tol)?.system;
        Ok(Uss { m, atoms: self.atoms.clone() })
    }

    /// Renames the external inputs.
    ///
    /// # Errors
    /// [`UncertainError::Dimension`] when the number of names is not [`Uss::ninputs`].
    pub fn with_input_names<S: Into<String>>(
        self,
        names: impl IntoIterator<Item = S>,
    ) -> Result<Uss> {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        if names.len() != self.ninputs() {
            return Err(UncertainError::Dimension {
                op: "with_input_names",
                detail: format!("{} names for {} inputs", names.len(), self.ninputs()),
            });
        }
        let r = self.delta_rows();
        let all: Vec<String> = self.m.input_names()[..r].iter().cloned().chain(names).collect();
        let m = self.m.with_input_names(all)?;
        Ok(Uss { m, atoms: self.atoms })
    }

    /// Renames the external outputs.
    ///
    /// # Errors
    /// [`UncertainError::Dimension`] when the number of names is not [`Uss::noutputs`].
    pub fn with_output_names<S: Into<String>>(
        self,
        names: impl IntoIterator<Item = S>,
    ) -> Result<Uss> {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        if names.len() != self.noutputs() {
            return Err(UncertainError::Dimension {
                op: "with_output_names",
                detail: format!("{} names for {} outputs", names.len(), self.noutputs()),
            });
        }
        let c = self.delta_cols();
        let all: Vec<String> = self.m.output_names()[..c].iter().cloned().chain(names).collect();
        let m = self.m.with_output_names(all)?;
        Ok(Uss { m, atoms: self.atoms })
    }

    /// Names of the external inputs.
    pub fn input_names(&self) -> &[String] {
        &self.m.input_names()[self.delta_rows()..]
    }

    /// Names of the external outputs.
    pub fn output_names(&self) -> &[String] {
        &self.m.output_names()[self.delta_cols()..]
    }
}

impl From<Ss> for Uss {
    fn from(sys: Ss) -> Uss {
        Uss::certain(sys)
    }
}

impl From<f64> for Uss {
    fn from(k: f64) -> Uss {
        Uss::constant(faer::mat![[k]])
    }
}

/// An uncertain real parameter (MATLAB `ureal`) as a 1×1 uncertain matrix; see
/// [`crate::atom`] for the normalisation δ ∈ [−1, 1].
///
/// # Errors
/// As [`Atom::real`].
///
/// # Example
/// ```
/// use uncertain::{Range, ureal, usubs, AtomValue};
/// let k = ureal("k", 2.0, Range::Percent(50.0))?; // k ∈ [1, 3]
/// let hi = usubs(&k, &[("k", AtomValue::Normalized(1.0))])?.to_ss()?;
/// assert!((hi.d()[(0, 0)] - 3.0).abs() < 1e-15);
/// # Ok::<(), uncertain::UncertainError>(())
/// ```
pub fn ureal(name: &str, nominal: f64, range: Range) -> Result<Uss> {
    Uss::from_atom(Atom::real(name, nominal, range)?)
}

/// An uncertain complex parameter `nominal + radius·δ`, |δ| ≤ 1 (MATLAB `ucomplex`), as a
/// 1×1 uncertain matrix.
///
/// # Errors
/// As [`Atom::complex`].
pub fn ucomplex(name: &str, nominal: f64, radius: f64) -> Result<Uss> {
    Uss::from_atom(Atom::complex(name, nominal, radius)?)
}

/// Unknown stable LTI dynamics of size rows×cols with ‖Δ‖∞ ≤ `bound` (MATLAB `ultidyn`).
///
/// # Errors
/// As [`Atom::dynamics`].
pub fn ultidyn(name: &str, rows: usize, cols: usize, bound: f64) -> Result<Uss> {
    Uss::from_atom(Atom::dynamics(name, rows, cols, bound, None)?)
}

/// Weighted unknown dynamics W(s)·Δ(s), ‖Δ‖∞ ≤ `bound`, with W rows×rows or SISO.
///
/// # Errors
/// As [`Atom::dynamics`].
pub fn ultidyn_weighted(
    name: &str,
    rows: usize,
    cols: usize,
    bound: f64,
    weight: &Ss,
) -> Result<Uss> {
    Uss::from_atom(Atom::dynamics(name, rows, cols, bound, Some(weight))?)
}

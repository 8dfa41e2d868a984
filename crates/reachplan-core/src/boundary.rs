//! Natural and weighted boundary conditions of any order (paper Section III).
//!
//! Minimise the criterion (26), in normalised time s = t / T and per axis,
//!
//! `Jbar = 1/2 int_0^1 (X^(n))^2 ds + 1/2 sum_i wbar_i (X^(i)(e) - target_i)^2
//!        + 1/2 (X_S(e) - target_S)^T Wbar (X_S(e) - target_S)`
//!
//! over polynomials of degree 2n - 1 (the optimum always lies there), where each boundary
//! entry (end e in {0, 1}, order i < n) is fixed (a hard constraint), natural (free) or
//! weighted, plus an optional symmetric PSD matrix weight over a set S of orders at each end.
//! Physical weights scale as `wbar_i = w_i T^(2n-1-2i)` (NOTES.md point 3), matrix weights as
//! `Wbar_ij = W_ij T^(2n-1-i-j)`, targets of order i as `T^i target_i`; the physical criterion
//! is `T^(1-2n) Jbar`.
//!
//! The natural conditions of the paper are never coded by hand (their printed signs are
//! wrong for odd n - 1 - i, NOTES.md point 1): the convex quadratic is minimised directly as
//! an equality-constrained linear least-squares problem in one of two formulations,
//!
//! - [`Formulation::Bernstein`]: the unknowns are the 2n boundary derivatives z = (X^(i)(0),
//!   X^(i)(1)); the Bernstein coefficients are the exact triangular map of z, the energy is
//!   `|R D M z|^2` with `R^T R` the Gram matrix of the degree n - 1 Bernstein basis, D the
//!   n-th derivative and M the Hermite map. Fixed entries are eliminated exactly.
//! - [`Formulation::Control`]: the unknowns are the start state z0 and the coefficients a of
//!   the control u = X^(n) in the orthonormal shifted Legendre basis (energy `|a|^2`); the end
//!   state is `z1 = P z0 + Q a` with closed-form P, Q. Fixed end entries are equality
//!   constraints, eliminated with a QR null-space basis.
//!
//! Both reduced problems are solved by SVD of the column-equilibrated matrix (no normal
//! equations), whose singular values give the condition estimate. The Hermite form is tried
//! first; when its condition estimate exceeds [`GOOD_CONDITION`] the control form is built
//! too and the better of the two is used. Above [`CONDITION_LIMIT`] the request fails with
//! [`ErrorKind::IllConditioned`] instead of returning an inaccurate trajectory.
//!
//! Uniqueness (NOTES.md point 2) is decided exactly, in rational arithmetic: the criterion is
//! strictly convex iff no nonzero polynomial of degree < n vanishes in every constrained order
//! (fixed, weighted with w > 0, or in the range of a matrix weight) at both ends.

use crate::bernstein::{binomial, Bernstein};
use crate::error::{CoreError, ErrorKind, Result};
use crate::minimum_effort::require_order;
use crate::profile::NormalizedProfile;
use crate::trajectory::{Axis, Trajectory};
use nalgebra::{DMatrix, DVector};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Zero};
use rayon::prelude::*;
use statrs::function::gamma::ln_gamma;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Condition estimate (2-norm, after column equilibration) below which the control form is
/// preferred to the Bernstein form (its effort |a|^2 has no cancellation).
pub const GOOD_CONDITION: f64 = 1e6;
/// Largest accepted condition estimate: above it the plan raises `IllConditioned`. With a
/// backward-stable solve the relative error of the boundary data is about
/// `condition * 1e-16`, so this bound keeps it below ~1e-6 in the worst case; the tested
/// contract (docs/boundary-conditions.md) is much tighter where the estimate is small.
pub const CONDITION_LIMIT: f64 = 1e8;

/// How one boundary entry (one derivative order at one end) is treated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Condition {
    /// A hard ("essential") condition: the derivative equals its value.
    Fixed,
    /// Free, settled by the optimisation (eqs. 19-23, corrected).
    Natural,
    /// A soft condition: the penalty `1/2 weight (x^(i) - target)^2` joins the criterion (26).
    /// `weight` >= 0; 0 is natural, +inf is fixed.
    Weighted(f64),
}

/// The two ends of the movement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    Start,
    End,
}

impl Side {
    /// The public name of the entry of order `order` at this end (`start`, `initial[0]`, ...).
    pub fn entry_name(self, order: usize) -> String {
        match (self, order) {
            (Side::Start, 0) => "start".to_string(),
            (Side::End, 0) => "end".to_string(),
            (Side::Start, i) => format!("initial[{}]", i - 1),
            (Side::End, i) => format!("final[{}]", i - 1),
        }
    }

    /// The public name of the boundary state of this end (`initial` or `final`).
    pub fn state_name(self) -> &'static str {
        match self {
            Side::Start => "initial",
            Side::End => "final",
        }
    }

    fn words(self) -> &'static str {
        match self {
            Side::Start => "at the start",
            Side::End => "at the end",
        }
    }
}

/// A word for the derivative of order i.
pub fn derivative_word(order: usize) -> String {
    const NAMES: [&str; 7] = ["position", "velocity", "acceleration", "jerk", "snap", "crackle", "pop"];
    NAMES.get(order).map(|s| s.to_string()).unwrap_or_else(|| format!("derivative {order}"))
}

/// A symmetric positive semi-definite weight matrix over a set of orders at one end:
/// penalty `1/2 (x_S - target_S)^T W (x_S - target_S)` with `x_S` the derivatives of the
/// listed orders.
#[derive(Clone, Debug, PartialEq)]
pub struct MatrixWeight {
    /// Distinct derivative orders (0 = position) below the order n of the problem.
    pub orders: Vec<usize>,
    /// Row-major k x k matrix, k = orders.len().
    pub weight: Vec<f64>,
}

/// The conditions of one end: one [`Condition`] per order 0..n-1 and an optional matrix
/// weight (its penalty adds to the per-order conditions).
#[derive(Clone, Debug, PartialEq)]
pub struct EndConditions {
    pub conditions: Vec<Condition>,
    pub matrix: Option<MatrixWeight>,
}

/// Which least-squares formulation solved a plan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Formulation {
    /// Unknowns: Bernstein coefficients of the position; fixed entries are difference
    /// constraints eliminated by a QR null-space basis.
    Bernstein,
    /// Unknowns: start state and Legendre coefficients of the control.
    Control,
}

impl Formulation {
    pub fn name(self) -> &'static str {
        match self {
            Formulation::Bernstein => "bernstein",
            Formulation::Control => "control",
        }
    }
}

// ------------------------------------------------------------------------------ normalisation

/// Exponent of the duration in the normalised weight of orders (i, j): 2n - 1 - i - j.
fn weight_exponent(order: usize, i: usize, j: usize) -> i32 {
    2 * order as i32 - 1 - i as i32 - j as i32
}

/// `wbar = w T^(2n-1-2i)` for the entry of derivative order `derivative` (NOTES.md point 3).
/// 0 and +inf are kept as they are.
pub fn normalized_weight(weight: f64, order: usize, derivative: usize, duration: f64) -> f64 {
    if weight == 0.0 || weight.is_infinite() {
        return weight;
    }
    weight * duration.powi(weight_exponent(order, derivative, derivative))
}

/// The physical weight of a normalised one (inverse of [`normalized_weight`]).
pub fn physical_weight(normalized: f64, order: usize, derivative: usize, duration: f64) -> f64 {
    if normalized == 0.0 || normalized.is_infinite() {
        return normalized;
    }
    normalized * duration.powi(-weight_exponent(order, derivative, derivative))
}

/// `Wbar_ij = W_ij T^(2n-1-i-j)` (a congruence: symmetry and semi-definiteness are kept).
pub fn normalized_matrix_weight(matrix: &MatrixWeight, order: usize, duration: f64) -> MatrixWeight {
    let k = matrix.orders.len();
    let mut weight = matrix.weight.clone();
    for r in 0..k {
        for c in 0..k {
            weight[r * k + c] *= duration.powi(weight_exponent(order, matrix.orders[r], matrix.orders[c]));
        }
    }
    MatrixWeight { orders: matrix.orders.clone(), weight }
}

// ------------------------------------------------------------------------------ validation

/// Check a weight: >= 0 (inf allowed), not NaN.
pub fn require_weight(argument: &str, weight: f64) -> Result<f64> {
    if weight >= 0.0 {
        Ok(weight)
    } else {
        Err(CoreError::invalid(
            argument,
            "a weight >= 0 (0 = natural, inf = fixed)",
            weight,
        ))
    }
}

/// Check a matrix weight for `side` of a problem of order `order`; returns it symmetrised
/// with tiny negative eigenvalues (rounding) clipped.
pub fn check_matrix_weight(side: Side, matrix: &MatrixWeight, order: usize) -> Result<MatrixWeight> {
    let name = format!("{}.weight_matrix", side.state_name());
    let orders_name = format!("{}.orders", side.state_name());
    let k = matrix.orders.len();
    if k == 0 {
        return Err(CoreError::invalid(&orders_name, "a non-empty list of derivative orders", "[]"));
    }
    for (r, &o) in matrix.orders.iter().enumerate() {
        if o >= order {
            return Err(CoreError::invalid(
                &orders_name,
                &format!("derivative orders from 0 to order - 1 = {}", order - 1),
                format!("{:?}", matrix.orders),
            ));
        }
        if matrix.orders[..r].contains(&o) {
            return Err(CoreError::invalid(&orders_name, "distinct derivative orders", format!("{:?}", matrix.orders)));
        }
    }
    if matrix.weight.len() != k * k {
        return Err(CoreError::invalid(
            &name,
            &format!("a {k} x {k} matrix (one row and column per order of {:?})", matrix.orders),
            format!("{} entries", matrix.weight.len()),
        ));
    }
    if let Some(v) = matrix.weight.iter().find(|v| !v.is_finite()) {
        return Err(CoreError::invalid(&name, "a matrix of finite numbers", v));
    }
    let scale = matrix.weight.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let w = DMatrix::from_row_slice(k, k, &matrix.weight);
    let asymmetry = (&w - w.transpose()).abs().max();
    if asymmetry > 1e-12 * scale {
        return Err(CoreError::invalid(
            &name,
            "symmetric",
            format!("a matrix with |W - W^T| = {asymmetry:e}"),
        ));
    }
    let symmetric = (&w + w.transpose()) * 0.5;
    let eigen = symmetric.clone().symmetric_eigen();
    let largest = eigen.eigenvalues.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let smallest = eigen.eigenvalues.min();
    if smallest < -1e-12 * largest {
        return Err(CoreError::invalid(
            &name,
            "positive semi-definite",
            format!("a matrix with eigenvalue {smallest:e}"),
        ));
    }
    let clipped = eigen.eigenvalues.map(|v| v.max(0.0));
    let rebuilt = &eigen.eigenvectors * DMatrix::from_diagonal(&clipped) * eigen.eigenvectors.transpose();
    let weight = if smallest < 0.0 { rebuilt } else { symmetric };
    Ok(MatrixWeight { orders: matrix.orders.clone(), weight: weight.transpose().as_slice().to_vec() })
}

fn check_end(side: Side, end: &EndConditions, order: usize) -> Result<EndConditions> {
    if end.conditions.len() != order {
        return Err(CoreError::invalid(
            side.state_name(),
            &format!("one condition per derivative order 0..{}", order - 1),
            format!("{} conditions", end.conditions.len()),
        ));
    }
    for (i, c) in end.conditions.iter().enumerate() {
        if let Condition::Weighted(w) = c {
            require_weight(&format!("{}.weight", side.entry_name(i)), *w)?;
        }
    }
    let matrix = match &end.matrix {
        Some(m) => Some(check_matrix_weight(side, m, order)?),
        None => None,
    };
    Ok(EndConditions { conditions: end.conditions.clone(), matrix })
}

// ------------------------------------------------------------------------------ uniqueness

/// The constrained entries of one end for the uniqueness test: per-order mask and the matrix
/// weight (normalised).
fn constrained(end: &EndConditions) -> Vec<bool> {
    end.conditions
        .iter()
        .map(|c| match c {
            Condition::Fixed => true,
            Condition::Natural => false,
            Condition::Weighted(w) => *w > 0.0,
        })
        .collect()
}

fn falling_int(k: usize, i: usize) -> BigInt {
    let mut v = BigInt::one();
    for m in 0..i {
        v *= BigInt::from(k - m);
    }
    v
}

/// Row of the i-th derivative of the monomials s^k (k < n) at one end.
fn derivative_row(side: Side, i: usize, n: usize) -> Vec<BigRational> {
    (0..n)
        .map(|k| match side {
            Side::Start => {
                if k == i {
                    BigRational::from_integer(falling_int(k, i))
                } else {
                    BigRational::zero()
                }
            }
            Side::End => {
                if k >= i {
                    BigRational::from_integer(falling_int(k, i))
                } else {
                    BigRational::zero()
                }
            }
        })
        .collect()
}

fn rational_rank(mut rows: Vec<Vec<BigRational>>, n: usize) -> usize {
    let mut rank = 0;
    for col in 0..n {
        let Some(p) = (rank..rows.len()).find(|&r| !rows[r][col].is_zero()) else { continue };
        rows.swap(rank, p);
        let pivot = rows[rank][col].clone();
        for r in 0..rows.len() {
            if r != rank && !rows[r][col].is_zero() {
                let factor = &rows[r][col] / &pivot;
                for c in col..n {
                    let delta = &factor * &rows[rank][c];
                    rows[r][c] -= delta;
                }
            }
        }
        rank += 1;
        if rank == rows.len() {
            break;
        }
    }
    rank
}

fn matrix_rows(side: Side, m: &MatrixWeight, n: usize) -> Vec<Vec<BigRational>> {
    let k = m.orders.len();
    let derivative: Vec<Vec<BigRational>> = m.orders.iter().map(|&o| derivative_row(side, o, n)).collect();
    (0..k)
        .map(|r| {
            let mut row = vec![BigRational::zero(); n];
            for c in 0..k {
                let w = m.weight[r * k + c];
                if w == 0.0 {
                    continue;
                }
                let w = BigRational::from_float(w).unwrap_or_else(BigRational::zero);
                for (x, d) in row.iter_mut().zip(&derivative[c]) {
                    *x += &w * d;
                }
            }
            row
        })
        .collect()
}

/// Whether the constrained orders determine every polynomial of degree < n (then the
/// criterion is strictly convex and the optimum unique).
fn is_unique(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]) -> bool {
    if matrices.iter().all(|m| m.is_none()) {
        if mask[0].iter().all(|b| *b) || mask[1].iter().all(|b| *b) {
            return true;
        }
        // Contiguous orders 0..k0 and 0..kT: unique iff k0 + kT + 2 >= n (NOTES.md point 2).
        let contiguous = |m: &[bool]| -> Option<usize> {
            let count = m.iter().take_while(|b| **b).count();
            if m[count..].iter().any(|b| *b) {
                None
            } else {
                Some(count)
            }
        };
        if let (Some(a), Some(b)) = (contiguous(mask[0]), contiguous(mask[1])) {
            return a + b >= n;
        }
    }
    rank_of(n, mask, matrices) == n
}

/// The ill-posed error: which entries to constrain (greedy, lowest orders first).
fn ill_posed_error(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]) -> CoreError {
    let mut masks = [mask[0].to_vec(), mask[1].to_vec()];
    let mut suggestions: Vec<(Side, usize)> = Vec::new();
    while !is_unique(n, [&masks[0], &masks[1]], matrices) && suggestions.len() < 2 * n {
        let mut added = false;
        'search: for i in 0..n {
            for (s, side) in [Side::Start, Side::End].into_iter().enumerate() {
                if masks[s][i] {
                    continue;
                }
                let mut trial = masks.clone();
                trial[s][i] = true;
                let before = rank_of(n, [&masks[0], &masks[1]], matrices);
                let after = rank_of(n, [&trial[0], &trial[1]], matrices);
                if after > before {
                    masks = trial;
                    suggestions.push((side, i));
                    added = true;
                    break 'search;
                }
            }
        }
        if !added {
            break;
        }
    }
    let fixed_words: Vec<String> = [Side::Start, Side::End]
        .into_iter()
        .enumerate()
        .flat_map(|(s, side)| {
            mask[s]
                .iter()
                .enumerate()
                .filter(|(_, c)| **c)
                .map(move |(i, _)| format!("{} {}", derivative_word(i), side.words()))
                .collect::<Vec<_>>()
        })
        .collect();
    let have = if fixed_words.is_empty() {
        "with no constrained boundary entry".to_string()
    } else {
        format!("with only {} constrained", fixed_words.join(", "))
    };
    let advice: Vec<String> = suggestions
        .iter()
        .map(|(side, i)| format!("{} {} ({})", derivative_word(*i), side.words(), side.entry_name(*i)))
        .collect();
    let argument = suggestions.first().map(|(s, i)| s.entry_name(*i)).unwrap_or_else(|| "initial".to_string());
    CoreError::new(
        ErrorKind::IllPosed,
        &argument,
        format!("constrained (fixed, or weighted with weight > 0) for a unique optimum of order {n}"),
        "a free entry",
    )
    .with_detail(format!(
        "the boundary conditions do not determine a unique optimum: {have}, a nonzero polynomial \
         of degree < {n} meets every constrained entry and costs nothing. Fix or weight (weight > 0) \
         also the {} (with orders 0..k0 constrained at the start and 0..kT at the end, \
         k0 + kT + 2 >= order is needed)",
        advice.join(" and the ")
    ))
}

fn rank_of(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]) -> usize {
    let mut rows = Vec::new();
    for (s, side) in [Side::Start, Side::End].into_iter().enumerate() {
        for (i, c) in mask[s].iter().enumerate() {
            if *c {
                rows.push(derivative_row(side, i, n));
            }
        }
        if let Some(m) = matrices[s] {
            rows.extend(matrix_rows(side, m, n));
        }
    }
    rational_rank(rows, n)
}

// ------------------------------------------------------------------------------ bases

/// The order-dependent matrices of both formulations (computed once per order).
#[derive(Clone, Debug)]
pub struct Bases {
    n: usize,
    /// z = zb b: boundary derivatives (s-derivatives 0..n-1 at s = 0, then at s = 1) of the
    /// Bernstein coefficients b of degree N = 2n - 1.
    zb: DMatrix<f64>,
    /// b = m z: the exact triangular Hermite map (inverse of zb).
    m: DMatrix<f64>,
    /// Bernstein form: energy rows `R D` (n x 2n), or None when the Cholesky factorisation
    /// of the Gram matrix fails in float64 (very high orders).
    bernstein_energy: Option<DMatrix<f64>>,
    /// Control form: z1 = P z0 + Q a.
    p: DMatrix<f64>,
    q: DMatrix<f64>,
}

impl Bases {
    pub fn new(n: usize) -> Bases {
        let big_n = 2 * n - 1;
        // Hermite map M: z -> Bernstein coefficients (columns = images of unit vectors).
        let mut m = DMatrix::zeros(2 * n, 2 * n);
        for c in 0..2 * n {
            let mut initial = vec![0.0; n];
            let mut final_ = vec![0.0; n];
            if c < n {
                initial[c] = 1.0;
            } else {
                final_[c - n] = 1.0;
            }
            let b = Bernstein::from_endpoint_derivatives(&initial, &final_);
            for (r, v) in b.coefficients().iter().enumerate() {
                m[(r, c)] = *v;
            }
        }
        // Boundary derivatives of a Bernstein polynomial: forward / backward differences.
        let mut zb = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            let factor: f64 = (0..i).map(|k| (big_n - k) as f64).product();
            for l in 0..=i {
                let sign = if (i - l) % 2 == 0 { 1.0 } else { -1.0 };
                zb[(i, l)] = factor * sign * binomial(i, l);
                let sign_end = if l % 2 == 0 { 1.0 } else { -1.0 };
                zb[(n + i, big_n - l)] = factor * sign_end * binomial(i, l);
            }
        }
        // n-th derivative: degree N Bernstein -> degree n - 1.
        let factor: f64 = (0..n).map(|k| (big_n - k) as f64).product();
        let mut d = DMatrix::zeros(n, 2 * n);
        for k in 0..n {
            for l in 0..=n {
                let sign = if (n - l) % 2 == 0 { 1.0 } else { -1.0 };
                d[(k, k + l)] = factor * sign * binomial(n, l);
            }
        }
        // Gram matrix of the degree n - 1 Bernstein basis.
        let deg = n - 1;
        let gram = DMatrix::from_fn(n, n, |i, j| {
            binomial(deg, i) * binomial(deg, j) / ((2 * deg + 1) as f64 * binomial(2 * deg, i + j))
        });
        let bernstein_energy = gram.cholesky().map(|ch| ch.l().transpose() * &d);
        // Control form.
        let ln_factorial = |k: usize| ln_gamma(k as f64 + 1.0);
        let p = DMatrix::from_fn(n, n, |i, j| if j >= i { (-ln_factorial(j - i)).exp() } else { 0.0 });
        let q = DMatrix::from_fn(n, n, |i, j| {
            let mm = n - 1 - i;
            if j > mm {
                return 0.0;
            }
            let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
            sign * ((2 * j + 1) as f64).sqrt()
                * (ln_factorial(mm) - ln_factorial(mm - j) - ln_factorial(mm + j + 1)).exp()
        });
        Bases { n, zb, m, bernstein_energy, p, q }
    }
}

// ------------------------------------------------------------------------------ solver

/// One factorised formulation: y = yf f + yt t, b = to_b y.
#[derive(Clone, Debug)]
struct Factorized {
    formulation: Formulation,
    condition: f64,
    yf: DMatrix<f64>,
    yt: DMatrix<f64>,
    /// None when y already is b (Bernstein form).
    to_b: Option<DMatrix<f64>>,
    /// Energy rows in y: the effort integral is |energy y|^2 (no cancellation through b).
    energy: DMatrix<f64>,
    /// z = zy y: boundary derivatives from y.
    zy: DMatrix<f64>,
}

/// The optimum of one axis in normalised units.
#[derive(Clone, Debug)]
pub struct Solution {
    /// Bernstein coefficients of the position over s in [0, 1] (degree 2n - 1).
    pub coefficients: Vec<f64>,
    pub formulation: Formulation,
    /// A-posteriori error estimate (condition x cancellation), <= CONDITION_LIMIT.
    pub estimate: f64,
    /// The normalised criterion (26): effort plus penalties.
    pub cost: f64,
}

/// A factorised normalised problem: maps its data (fixed values, targets) to the Bernstein
/// coefficients of the optimum. Shared by every axis.
#[derive(Clone, Debug)]
pub struct Solver {
    n: usize,
    /// The better-conditioned formulation first.
    candidates: Vec<Factorized>,
    /// z indices of the fixed entries (the data vector f in this order).
    fixed: Vec<usize>,
    /// (z index, wbar) of the soft scalar entries (targets t in this order).
    weighted: Vec<(usize, f64)>,
    /// Normalised matrix weights per end (z indices, Wbar row-major).
    matrices: Vec<(Vec<usize>, Vec<f64>)>,
    description: String,
}

struct Assembled {
    /// Least-squares rows (energy, then penalties) in y.
    a: DMatrix<f64>,
    /// Targets -> right-hand side of the rows of a.
    rt: DMatrix<f64>,
    /// Equality rows in y (fixed entries).
    e: DMatrix<f64>,
    /// Whether e is a row selection of the identity (no QR needed).
    selection: bool,
    to_b: Option<DMatrix<f64>>,
    energy: DMatrix<f64>,
    zy: DMatrix<f64>,
}

/// (yf, yt, condition) of one formulation.
fn reduce(asm: &Assembled, fixed: &[usize]) -> Option<(DMatrix<f64>, DMatrix<f64>, f64)> {
    let size = asm.a.ncols();
    let (ep, nb, e_condition) = particular_and_null_space(asm, fixed)?;
    let ntargets = asm.rt.ncols();
    if nb.ncols() == 0 {
        return Some((ep, DMatrix::zeros(size, ntargets), e_condition));
    }
    let mut reduced = &asm.a * &nb;
    let f = reduced.ncols();
    let mut col_scale = vec![1.0; f];
    for c in 0..f {
        let norm = reduced.column(c).norm();
        if norm == 0.0 || !norm.is_finite() {
            return None;
        }
        col_scale[c] = 1.0 / norm;
        reduced.column_mut(c).scale_mut(1.0 / norm);
    }
    let svd = reduced.svd(true, true);
    let sv = &svd.singular_values;
    let (smin, smax) = (sv.min(), sv.max());
    if !(smin > 0.0) || !smin.is_finite() || !smax.is_finite() {
        return None;
    }
    let condition = (smax / smin).max(e_condition);
    let u = svd.u.as_ref()?;
    let vt = svd.v_t.as_ref()?;
    // pinv = S V diag(1/sigma) U^T.
    let mut pinv = vt.transpose() * DMatrix::from_diagonal(&sv.map(|s| 1.0 / s)) * u.transpose();
    for c in 0..f {
        pinv.row_mut(c).scale_mut(col_scale[c]);
    }
    let nbp = &nb * &pinv;
    let yf = &ep - &nbp * (&asm.a * &ep);
    let yt = &nbp * &asm.rt;
    Some((yf, yt, condition))
}


/// The equality constraints E y = f: particular-solution map ep (y = ep f + nb w), a
/// null-space basis nb of E, and the condition of the row-equilibrated E.
fn particular_and_null_space(asm: &Assembled, fixed: &[usize]) -> Option<(DMatrix<f64>, DMatrix<f64>, f64)> {
    let size = asm.a.ncols();
    let k = asm.e.nrows();
    // Particular solution map ep (size x k) and null-space basis nb (size x f).
    let (ep, nb, e_condition) = if asm.selection {
        let mut ep = DMatrix::zeros(size, k);
        for (c, &idx) in fixed.iter().enumerate() {
            ep[(idx, c)] = 1.0;
        }
        let free: Vec<usize> = (0..size).filter(|i| !fixed.contains(i)).collect();
        let mut nb = DMatrix::zeros(size, free.len());
        for (c, &idx) in free.iter().enumerate() {
            nb[(idx, c)] = 1.0;
        }
        (ep, nb, 1.0)
    } else if k == 0 {
        (DMatrix::zeros(size, 0), DMatrix::identity(size, size), 1.0)
    } else {
        // Row-equilibrate E, QR of the square padded E^T: Q = [Q1 Q2], E^T = Q1 R1.
        let mut e = asm.e.clone();
        let mut row_scale = vec![1.0; k];
        for r in 0..k {
            let norm = e.row(r).norm();
            if norm == 0.0 || !norm.is_finite() {
                return None;
            }
            row_scale[r] = 1.0 / norm;
            e.row_mut(r).scale_mut(1.0 / norm);
        }
        let mut padded = DMatrix::zeros(size, size);
        padded.view_mut((0, 0), (size, k)).copy_from(&e.transpose());
        let qr = padded.qr();
        let q = qr.q();
        let r1 = qr.r().view((0, 0), (k, k)).into_owned();
        let sv = r1.clone().singular_values();
        if !(sv.min() > 0.0) {
            return None;
        }
        let e_condition = sv.max() / sv.min();
        // ep = Q1 R1^-T diag(row_scale).
        let r1t_inv = r1.transpose().try_inverse()?;
        let ep = q.view((0, 0), (size, k)) * r1t_inv * DMatrix::from_diagonal(&DVector::from_vec(row_scale));
        let nb = q.view((0, k), (size, size - k)).into_owned();
        (ep, nb, e_condition)
    };
    Some((ep, nb, e_condition))
}

/// Penalty rows over z: returns (rows in z (count x 2n), rt (count x ntargets)).
fn penalty_rows(n: usize, weighted: &[(usize, f64)], matrices: &[(Vec<usize>, Vec<f64>)]) -> (DMatrix<f64>, DMatrix<f64>) {
    let ntargets = weighted.len() + matrices.iter().map(|(ix, _)| ix.len()).sum::<usize>();
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let mut rhs: Vec<Vec<f64>> = Vec::new();
    for (t, &(idx, w)) in weighted.iter().enumerate() {
        let root = w.sqrt();
        let mut row = vec![0.0; 2 * n];
        row[idx] = root;
        let mut r = vec![0.0; ntargets];
        r[t] = root;
        rows.push(row);
        rhs.push(r);
    }
    let mut offset = weighted.len();
    for (indices, weight) in matrices {
        let k = indices.len();
        let eigen = DMatrix::from_row_slice(k, k, weight).symmetric_eigen();
        for e in 0..k {
            let lambda = eigen.eigenvalues[e];
            if lambda <= 0.0 {
                continue;
            }
            let root = lambda.sqrt();
            let mut row = vec![0.0; 2 * n];
            let mut r = vec![0.0; ntargets];
            for (c, &idx) in indices.iter().enumerate() {
                row[idx] += root * eigen.eigenvectors[(c, e)];
                r[offset + c] = root * eigen.eigenvectors[(c, e)];
            }
            rows.push(row);
            rhs.push(r);
        }
        offset += k;
    }
    let count = rows.len();
    (
        DMatrix::from_fn(count, 2 * n, |r, c| rows[r][c]),
        DMatrix::from_fn(count, ntargets, |r, c| rhs[r][c]),
    )
}

fn assemble(bases: &Bases, formulation: Formulation, fixed: &[usize], prows: &DMatrix<f64>, prt: &DMatrix<f64>) -> Option<Assembled> {
    let n = bases.n;
    // z = zy y, energy rows in y.
    let (zy, energy, to_b) = match formulation {
        Formulation::Bernstein => (bases.zb.clone(), bases.bernstein_energy.clone()?, None),
        Formulation::Control => {
            let mut z = DMatrix::zeros(2 * n, 2 * n);
            z.view_mut((0, 0), (n, n)).fill_with_identity();
            z.view_mut((n, 0), (n, n)).copy_from(&bases.p);
            z.view_mut((n, n), (n, n)).copy_from(&bases.q);
            let mut energy = DMatrix::zeros(n, 2 * n);
            energy.view_mut((0, n), (n, n)).fill_with_identity();
            let to_b = &bases.m * &z;
            (z, energy, Some(to_b))
        }
    };
    let penalties = prows * &zy;
    let mut a = DMatrix::zeros(n + penalties.nrows(), 2 * n);
    a.view_mut((0, 0), (n, 2 * n)).copy_from(&energy);
    a.view_mut((n, 0), (penalties.nrows(), 2 * n)).copy_from(&penalties);
    let mut rt = DMatrix::zeros(n + prt.nrows(), prt.ncols());
    rt.view_mut((n, 0), (prt.nrows(), prt.ncols())).copy_from(prt);
    let e = DMatrix::from_fn(fixed.len(), 2 * n, |r, c| zy[(fixed[r], c)]);
    let selection = match formulation {
        Formulation::Bernstein => false,
        Formulation::Control => fixed.iter().all(|&i| i < n),
    };
    Some(Assembled { a, rt, e, selection, to_b, energy, zy })
}

/// Uniqueness cache key: order and constrained masks (no matrix weights).
type UniqueKey = (usize, Vec<bool>, Vec<bool>);

fn unique_cache() -> &'static Mutex<HashMap<UniqueKey, bool>> {
    static CACHE: std::sync::OnceLock<Mutex<HashMap<UniqueKey, bool>>> = std::sync::OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

fn bases_cache(n: usize) -> Arc<Bases> {
    static CACHE: std::sync::OnceLock<Mutex<HashMap<usize, Arc<Bases>>>> = std::sync::OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(b) = cache.lock().unwrap().get(&n) {
        return b.clone();
    }
    let b = Arc::new(Bases::new(n));
    cache.lock().unwrap().insert(n, b.clone());
    b
}

/// Check uniqueness exactly (cached for problems without matrix weights).
pub fn check_unique(n: usize, start: &EndConditions, end: &EndConditions) -> Result<()> {
    let masks = [constrained(start), constrained(end)];
    let matrices = [start.matrix.as_ref(), end.matrix.as_ref()];
    let unique = if matrices.iter().all(|m| m.is_none()) {
        let key = (n, masks[0].clone(), masks[1].clone());
        let cached = unique_cache().lock().unwrap().get(&key).copied();
        match cached {
            Some(u) => u,
            None => {
                let u = is_unique(n, [&masks[0], &masks[1]], matrices);
                unique_cache().lock().unwrap().insert(key, u);
                u
            }
        }
    } else {
        is_unique(n, [&masks[0], &masks[1]], matrices)
    };
    if unique {
        Ok(())
    } else {
        Err(ill_posed_error(n, [&masks[0], &masks[1]], matrices))
    }
}

fn describe(start: &EndConditions, end: &EndConditions) -> String {
    let names = |c: &EndConditions| -> String {
        let mut parts: Vec<String> = c
            .conditions
            .iter()
            .map(|x| match x {
                Condition::Fixed => "fixed".to_string(),
                Condition::Natural => "natural".to_string(),
                Condition::Weighted(w) => format!("weighted(wbar={w:.3e})"),
            })
            .collect();
        if let Some(m) = &c.matrix {
            parts.push(format!("matrix weight over orders {:?}", m.orders));
        }
        parts.join(", ")
    };
    format!("start [{}], end [{}]", names(start), names(end))
}

fn ill_conditioned(n: usize, description: &str, estimate: f64) -> CoreError {
    CoreError::ill_conditioned(
        "order",
        format!("an order float64 can solve with these boundary conditions ({description}) to the accuracy contract"),
        n,
    )
    .with_detail(format!(
        "the error estimate (condition x cancellation) of the Bernstein and control formulations \
         is {estimate:.2e} > {CONDITION_LIMIT:.0e}. Use a lower order, fix more boundary entries, \
         or normalised weights wbar_i = w_i T^(2n-1-2i) closer to 1"
    ))
}

impl Solver {
    /// Factorise the normalised problem of order n (conditions with normalised weights).
    /// Checks uniqueness (IllPosed) and conditioning (IllConditioned).
    pub fn new(n: usize, start: &EndConditions, end: &EndConditions) -> Result<Solver> {
        check_unique(n, start, end)?;
        let bases = bases_cache(n);
        let mut fixed = Vec::new();
        let mut weighted = Vec::new();
        for (s, conditions) in [&start.conditions, &end.conditions].into_iter().enumerate() {
            for (i, c) in conditions.iter().enumerate() {
                let idx = s * n + i;
                match c {
                    Condition::Fixed => fixed.push(idx),
                    Condition::Weighted(w) if w.is_infinite() => fixed.push(idx),
                    Condition::Weighted(w) if *w > 0.0 => weighted.push((idx, *w)),
                    _ => {}
                }
            }
        }
        let description = describe(start, end);
        let mut matrices = Vec::new();
        for (s, (side, m)) in [(Side::Start, &start.matrix), (Side::End, &end.matrix)].into_iter().enumerate() {
            if let Some(m) = m {
                if m.weight.iter().any(|v| !v.is_finite()) {
                    return Err(CoreError::ill_conditioned(
                        &format!("{}.weight_matrix", side.state_name()),
                        "a matrix whose normalised form W_ij T^(2n-1-i-j) is finite in float64",
                        "a matrix that overflows",
                    )
                    .with_detail("use a duration or weights of moderate size"));
                }
                matrices.push((m.orders.iter().map(|o| s * n + o).collect(), m.weight.clone()));
            }
        }
        if let Some((_, w)) = weighted.iter().find(|(_, w)| !w.is_finite()) {
            return Err(ill_conditioned(n, &description, *w));
        }
        let (prows, prt) = penalty_rows(n, &weighted, &matrices);
        let mut candidates: Vec<Factorized> = Vec::new();
        // Both formulations; the control form first when it is well conditioned (its
        // unknowns give the effort |a|^2 without cancellation), else the better conditioned
        // first. `solve` falls back to the other when the a-posteriori estimate fails.
        for formulation in [Formulation::Control, Formulation::Bernstein] {
            let Some(asm) = assemble(&bases, formulation, &fixed, &prows, &prt) else { continue };
            if let Some((yf, yt, condition)) = reduce(&asm, &fixed) {
                if condition <= CONDITION_LIMIT {
                    candidates.push(Factorized {
                        formulation,
                        condition,
                        yf,
                        yt,
                        to_b: asm.to_b,
                        energy: asm.energy,
                        zy: asm.zy,
                    });
                }
            }
        }
        let rank = |c: &Factorized| {
            if c.formulation == Formulation::Control && c.condition <= GOOD_CONDITION {
                0.0
            } else {
                c.condition
            }
        };
        candidates.sort_by(|a, b| rank(a).total_cmp(&rank(b)));
        if candidates.is_empty() {
            return Err(ill_conditioned(n, &description, f64::INFINITY));
        }
        Ok(Solver { n, candidates, fixed, weighted, matrices, description })
    }

    /// Formulation and condition estimate of the preferred factorisation.
    pub fn formulation(&self) -> Formulation {
        self.candidates[0].formulation
    }

    pub fn condition(&self) -> f64 {
        self.candidates[0].condition
    }

    /// Optimal normalised Bernstein coefficients (length 2n) for fixed values `f` (one per
    /// fixed entry, start orders then end orders) and targets `t` (one per weighted entry,
    /// then the matrix targets of the start and the end in the order of their orders).
    /// Returns (coefficients, formulation used, error estimate). Fixed positions are
    /// reproduced exactly. A formulation whose a-posteriori error estimate (condition x
    /// cancellation in forming b) exceeds the limit is not used.
    pub fn solve(&self, f: &[f64], t: &[f64]) -> Result<Solution> {
        let size = 2 * self.n;
        let mut worst = 0.0_f64;
        for candidate in &self.candidates {
            let y: Vec<f64> = (0..size)
                .map(|r| {
                    let mut v = 0.0;
                    for (c, x) in f.iter().enumerate() {
                        v += candidate.yf[(r, c)] * x;
                    }
                    for (c, x) in t.iter().enumerate() {
                        v += candidate.yt[(r, c)] * x;
                    }
                    v
                })
                .collect();
            let y_copy = y.clone();
            let (mut b, amplification) = match &candidate.to_b {
                None => (y, 1.0),
                Some(to_b) => {
                    // The solve's error is norm-wise in y (~ eps condition |y|): its image
                    // in b is bounded by |y|_inf |to_b|_inf, relative to the size of b.
                    let mut b = vec![0.0; size];
                    let mut row_norm = 0.0_f64;
                    for r in 0..size {
                        let mut v = 0.0;
                        let mut m = 0.0;
                        for c in 0..size {
                            v += to_b[(r, c)] * y[c];
                            m += to_b[(r, c)].abs();
                        }
                        b[r] = v;
                        row_norm = row_norm.max(m);
                    }
                    let y_norm = y.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                    let scale = b.iter().chain(f).chain(t).fold(0.0_f64, |a, v| a.max(v.abs()));
                    let amplification =
                        if y_norm == 0.0 { 1.0 } else { (y_norm * row_norm / scale).max(1.0) };
                    (b, amplification)
                }
            };
            let estimate = candidate.condition * amplification;
            if !(estimate <= CONDITION_LIMIT) || b.iter().any(|v| !v.is_finite()) {
                worst = worst.max(estimate);
                continue;
            }
            // Exact end positions when they are fixed.
            for (c, &idx) in self.fixed.iter().enumerate() {
                if idx == 0 {
                    b[0] = f[c];
                } else if idx == self.n {
                    b[size - 1] = f[c];
                }
            }
            // The criterion from the solver's own unknowns: |energy y|^2 and z = zy y.
            let yv = DVector::from_vec(y_copy);
            let energy = 0.5 * (&candidate.energy * &yv).norm_squared();
            let mut z: Vec<f64> = (&candidate.zy * &yv).iter().copied().collect();
            for (c, &idx) in self.fixed.iter().enumerate() {
                z[idx] = f[c];
            }
            let cost = energy + self.penalty_at(&z, t);
            return Ok(Solution { coefficients: b, formulation: candidate.formulation, estimate, cost });
        }
        Err(ill_conditioned(self.n, &self.description, worst))
    }

    /// The normalised penalty part of the criterion at boundary derivatives z.
    fn penalty_at(&self, z: &[f64], t: &[f64]) -> f64 {
        let mut total = 0.0;
        for (c, &(idx, w)) in self.weighted.iter().enumerate() {
            let d = z[idx] - t[c];
            total += 0.5 * w * d * d;
        }
        let mut offset = self.weighted.len();
        for (indices, weight) in &self.matrices {
            let k = indices.len();
            for r in 0..k {
                for c in 0..k {
                    let dr = z[indices[r]] - t[offset + r];
                    let dc = z[indices[c]] - t[offset + c];
                    total += 0.5 * weight[r * k + c] * dr * dc;
                }
            }
            offset += k;
        }
        total
    }
}

// ------------------------------------------------------------------------------ physical plans

/// The data of one end for a plan with `dims` axes, physical units.
#[derive(Clone, Debug)]
pub struct EndData {
    pub conditions: EndConditions,
    /// `values[i][d]`: the value (fixed) or target (weighted) of order i on axis d; ignored
    /// for natural entries.
    pub values: Vec<Vec<f64>>,
    /// Targets of the matrix weight, `matrix_targets[r][d]` for its r-th order.
    pub matrix_targets: Vec<Vec<f64>>,
}

/// A solved plan.
#[derive(Clone, Debug)]
pub struct Plan {
    pub trajectory: Trajectory,
    pub formulation: Formulation,
    pub condition: f64,
    /// Normalised Bernstein coefficients per axis (positions, s in [0, 1]).
    pub coefficients: Vec<Vec<f64>>,
}

fn normalize_end(end: &EndConditions, n: usize, duration: f64) -> EndConditions {
    EndConditions {
        conditions: end
            .conditions
            .iter()
            .enumerate()
            .map(|(i, c)| match c {
                Condition::Weighted(w) => Condition::Weighted(normalized_weight(*w, n, i, duration)),
                other => *other,
            })
            .collect(),
        matrix: end.matrix.as_ref().map(|m| normalized_matrix_weight(m, n, duration)),
    }
}

fn check_values(side: Side, data: &EndData, n: usize, dims: usize) -> Result<()> {
    if data.values.len() != n {
        return Err(CoreError::invalid(
            side.state_name(),
            &format!("one value per derivative order 0..{}", n - 1),
            format!("{} values", data.values.len()),
        ));
    }
    for (i, c) in data.conditions.conditions.iter().enumerate() {
        let name = side.entry_name(i);
        if data.values[i].len() != dims {
            return Err(CoreError::invalid(&name, &format!("a value per axis ({dims})"), format!("{} values", data.values[i].len())));
        }
        if !matches!(c, Condition::Natural) {
            if let Some(v) = data.values[i].iter().find(|v| !v.is_finite()) {
                let what = if matches!(c, Condition::Fixed) { "value" } else { "target" };
                return Err(CoreError::invalid(&name, &format!("a finite {what}"), v));
            }
        }
    }
    if let Some(m) = &data.conditions.matrix {
        let name = format!("{}.targets", side.state_name());
        if data.matrix_targets.len() != m.orders.len() {
            return Err(CoreError::invalid(&name, &format!("one target per order of {:?}", m.orders), format!("{} targets", data.matrix_targets.len())));
        }
        for row in &data.matrix_targets {
            if row.len() != dims {
                return Err(CoreError::invalid(&name, &format!("a value per axis ({dims})"), format!("{} values", row.len())));
            }
            if let Some(v) = row.iter().find(|v| !v.is_finite()) {
                return Err(CoreError::invalid(&name, "finite", v));
            }
        }
    }
    Ok(())
}

/// Split the physical data of one axis into the solver's (f, t) vectors, normalised.
fn axis_data(_order: usize, duration: f64, ends: [&EndData; 2], d: usize, f: &mut Vec<f64>, t: &mut Vec<f64>) {
    f.clear();
    t.clear();
    let scale = |i: usize| duration.powi(i as i32);
    for data in ends {
        for (i, c) in data.conditions.conditions.iter().enumerate() {
            let v = data.values[i][d] * scale(i);
            match c {
                Condition::Fixed => f.push(v),
                Condition::Weighted(w) if w.is_infinite() => f.push(v),
                _ => {}
            }
        }
    }
    for data in ends {
        for (i, c) in data.conditions.conditions.iter().enumerate() {
            if let Condition::Weighted(w) = c {
                if *w > 0.0 && w.is_finite() {
                    t.push(data.values[i][d] * scale(i));
                }
            }
        }
    }
    for data in ends {
        if let Some(m) = &data.conditions.matrix {
            for (r, o) in m.orders.iter().enumerate() {
                t.push(data.matrix_targets[r][d] * scale(*o));
            }
        }
    }
}

/// Cached kernels by structure key (its length 2n gives the order).
fn lean_cache() -> &'static Mutex<HashMap<Vec<u8>, Option<Arc<Lean>>>> {
    static CACHE: std::sync::OnceLock<Mutex<HashMap<Vec<u8>, Option<Arc<Lean>>>>> = std::sync::OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

fn kind_of(c: &Condition) -> Kind {
    match c {
        Condition::Fixed => Kind::Fixed,
        Condition::Natural => Kind::Natural,
        Condition::Weighted(_) => Kind::Weighted,
    }
}

/// Single plans without matrix weights: the cached control-form kernel of their structure
/// (the factorisation does not depend on the weights), used when its estimate is at most
/// [`GOOD_CONDITION`]; None sends the plan to the general two-formulation solver.
fn plan_cached(n: usize, start_time: f64, duration: f64, start: &EndData, end: &EndData, dims: usize) -> Result<Option<Plan>> {
    if start.conditions.matrix.is_some() || end.conditions.matrix.is_some() || 2 * n > LEAN_SIZE {
        return Ok(None);
    }
    let normalized = [normalize_end(&start.conditions, n, duration), normalize_end(&end.conditions, n, duration)];
    let ends = [
        EndData { conditions: normalized[0].clone(), values: vec![], matrix_targets: vec![] },
        EndData { conditions: normalized[1].clone(), values: vec![], matrix_targets: vec![] },
    ];
    let key = structure_key(&ends);
    let cached = lean_cache().lock().unwrap().get(&key).cloned();
    let lean = match cached {
        Some(lean) => lean,
        None => {
            check_unique(n, &normalized[0], &normalized[1])?;
            let fixed: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 0).map(|(i, _)| i).collect();
            let weighted: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 2).map(|(i, _)| i).collect();
            let lean = BatchGroup::new(n, Formulation::Control, fixed, weighted)
                .and_then(|g| Lean::new(&g))
                .map(Arc::new);
            lean_cache().lock().unwrap().insert(key, lean.clone());
            lean
        }
    };
    let Some(lean) = lean else { return Ok(None) };
    let data = [start, end];
    let kinds: Vec<Vec<Kind>> = data.iter().map(|e| e.conditions.conditions.iter().map(kind_of).collect()).collect();
    let weights: Vec<Vec<[f64; 1]>> = data
        .iter()
        .map(|e| {
            e.conditions
                .conditions
                .iter()
                .map(|c| [if let Condition::Weighted(w) = c { *w } else { 0.0 }])
                .collect()
        })
        .collect();
    let weight_slices: Vec<Vec<&[f64]>> = weights.iter().map(|w| w.iter().map(|x| x.as_slice()).collect()).collect();
    let size = 2 * n;
    let mut tri = vec![0.0; size * size];
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(dims);
    let mut coefficients = Vec::with_capacity(dims);
    let mut axes = Vec::with_capacity(dims);
    let mut cost = 0.0;
    let mut condition = 0.0_f64;
    let durations = [duration];
    for d in 0..dims {
        let values: Vec<Vec<[f64; 1]>> = data.iter().map(|e| e.values.iter().map(|v| [v[d]]).collect()).collect();
        let value_slices: Vec<Vec<&[f64]>> = values.iter().map(|v| v.iter().map(|x| x.as_slice()).collect()).collect();
        let input = BatchInput {
            order: n,
            kinds: [&kinds[0], &kinds[1]],
            durations: &durations,
            values: [&value_slices[0], &value_slices[1]],
            weights: [&weight_slices[0], &weight_slices[1]],
        };
        let mut out = vec![0.0; size];
        let Some((value, estimate)) = lean.solve(&input, 0, &mut out, &mut tri, GOOD_CONDITION) else { return Ok(None) };
        cost += value;
        condition = condition.max(estimate);
        let profile = Bernstein::new(out);
        coefficients.push(profile.coefficients().to_vec());
        profiles.push(Arc::new(profile));
        axes.push(Axis { profile: d, offset: 0.0, scale: 1.0 });
    }
    let trajectory = Trajectory::new(start_time, duration, profiles, axes, cost)?;
    Ok(Some(Plan { trajectory, formulation: Formulation::Control, condition, coefficients }))
}

/// One 1-D plan without matrix weights from flat arrays (the fast entry of the Python
/// binding): `kinds[e * n + i]`, physical `weights` (read for weighted entries) and
/// `values` (value or target; ignored for natural entries), start orders then end orders.
pub fn plan_scalar(order: usize, start_time: f64, duration: f64, kinds: &[Kind], weights: &[f64], values: &[f64]) -> Result<Plan> {
    let n = require_order(order)?;
    crate::error::require_finite("start_time", start_time)?;
    crate::error::require_positive("duration", duration)?;
    let size = 2 * n;
    if kinds.len() != size || weights.len() != size || values.len() != size {
        return Err(CoreError::invalid("initial", &format!("2 x {n} boundary entries"), kinds.len()));
    }
    let side_of = |z: usize| if z < n { (Side::Start, z) } else { (Side::End, z - n) };
    // The structure key (0 fixed, 1 natural, 2 soft per entry) on the stack for the cache
    // lookup (allocated only when a new structure is cached); orders beyond the lean kernel
    // only validate their entries here and use the general solver below.
    let mut key_buffer = [0u8; LEAN_SIZE];
    let mut push = |z: usize, code: u8| {
        if z < LEAN_SIZE {
            key_buffer[z] = code;
        }
    };
    for z in 0..size {
        let (side, i) = side_of(z);
        match kinds[z] {
            Kind::Natural => push(z, 1),
            Kind::Fixed | Kind::Weighted => {
                if !values[z].is_finite() {
                    let what = if kinds[z] == Kind::Fixed { "a finite value" } else { "a finite target" };
                    return Err(CoreError::invalid(&side.entry_name(i), what, values[z]));
                }
                if kinds[z] == Kind::Fixed {
                    push(z, 0);
                } else {
                    // (The entry's name is formatted only for the error.)
                    let w = if weights[z] >= 0.0 {
                        weights[z]
                    } else {
                        require_weight(&format!("{}.weight", side.entry_name(i)), weights[z])?
                    };
                    let wbar = normalized_weight(w, n, i, duration);
                    push(z, if wbar == 0.0 { 1 } else if wbar.is_infinite() { 0 } else { 2 });
                }
            }
        }
    }
    if size <= LEAN_SIZE {
        let key = &key_buffer[..size];
        let cached = lean_cache().lock().unwrap().get(key).cloned();
        let lean = match cached {
            Some(lean) => lean,
            None => {
                let structure = |e: usize| EndConditions {
                    conditions: (0..n)
                        .map(|i| match key[e * n + i] {
                            0 => Condition::Fixed,
                            1 => Condition::Natural,
                            _ => Condition::Weighted(1.0),
                        })
                        .collect(),
                    matrix: None,
                };
                check_unique(n, &structure(0), &structure(1))?;
                let fixed: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 0).map(|(i, _)| i).collect();
                let weighted: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 2).map(|(i, _)| i).collect();
                let lean = BatchGroup::new(n, Formulation::Control, fixed, weighted).and_then(|g| Lean::new(&g)).map(Arc::new);
                lean_cache().lock().unwrap().insert(key.to_vec(), lean.clone());
                lean
            }
        };
        if let Some(lean) = lean {
            // One-plan "batch" views on stack arrays (no allocation per call).
            let mut value_slices: [&[f64]; LEAN_SIZE] = [&[]; LEAN_SIZE];
            let mut weight_slices: [&[f64]; LEAN_SIZE] = [&[]; LEAN_SIZE];
            for z in 0..size {
                value_slices[z] = std::slice::from_ref(&values[z]);
                weight_slices[z] = std::slice::from_ref(&weights[z]);
            }
            let input = BatchInput {
                order: n,
                kinds: [&kinds[..n], &kinds[n..]],
                durations: &[duration],
                values: [&value_slices[..n], &value_slices[n..]],
                weights: [&weight_slices[..n], &weight_slices[n..]],
            };
            let mut out = vec![0.0; size];
            let mut tri = [0.0; LEAN_SIZE * LEAN_SIZE];
            if let Some((cost, estimate)) = lean.solve(&input, 0, &mut out, &mut tri, GOOD_CONDITION) {
                let profile = Bernstein::new(out);
                let coefficients = vec![profile.coefficients().to_vec()];
                let trajectory = Trajectory::new(start_time, duration, vec![Arc::new(profile)], vec![Axis { profile: 0, offset: 0.0, scale: 1.0 }], cost)?;
                return Ok(Plan { trajectory, formulation: Formulation::Control, condition: estimate, coefficients });
            }
        }
    }
    // The general solver.
    let end_data = |e: usize| EndData {
        conditions: EndConditions {
            conditions: (0..n)
                .map(|i| match kinds[e * n + i] {
                    Kind::Fixed => Condition::Fixed,
                    Kind::Natural => Condition::Natural,
                    Kind::Weighted => Condition::Weighted(weights[e * n + i]),
                })
                .collect(),
            matrix: None,
        },
        values: (0..n).map(|i| vec![if kinds[e * n + i] == Kind::Natural { 0.0 } else { values[e * n + i] }]).collect(),
        matrix_targets: vec![],
    };
    plan(n, start_time, duration, &end_data(0), &end_data(1))
}

/// Plan the movement minimising criterion (26) with the given boundary conditions.
/// Values are physical (derivative i in unit/s^i); weights physical (NOTES.md point 3).
pub fn plan(order: usize, start_time: f64, duration: f64, start: &EndData, end: &EndData) -> Result<Plan> {
    require_order(order)?;
    crate::error::require_finite("start_time", start_time)?;
    crate::error::require_positive("duration", duration)?;
    let n = order;
    let start_conditions = check_end(Side::Start, &start.conditions, n)?;
    let end_conditions = check_end(Side::End, &end.conditions, n)?;
    let dims = start.values.first().map(|v| v.len()).unwrap_or(0);
    if dims == 0 {
        return Err(CoreError::invalid("start", "a position with at least one axis", "none"));
    }
    check_values(Side::Start, start, n, dims)?;
    check_values(Side::End, end, n, dims)?;
    let start = EndData { conditions: start_conditions, ..start.clone() };
    let end = EndData { conditions: end_conditions, ..end.clone() };
    if let Some(plan) = plan_cached(n, start_time, duration, &start, &end, dims)? {
        return Ok(plan);
    }
    let solver = Solver::new(
        n,
        &normalize_end(&start.conditions, n, duration),
        &normalize_end(&end.conditions, n, duration),
    )?;
    let mut f = Vec::new();
    let mut t = Vec::new();
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(dims);
    let mut coefficients = Vec::with_capacity(dims);
    let mut axes = Vec::with_capacity(dims);
    let mut normalized_cost = 0.0;
    let mut formulation = solver.formulation();
    let mut condition = 0.0_f64;
    for d in 0..dims {
        axis_data(n, duration, [&start, &end], d, &mut f, &mut t);
        let solution = solver.solve(&f, &t)?;
        formulation = solution.formulation;
        condition = condition.max(solution.estimate);
        normalized_cost += solution.cost;
        let profile = Bernstein::new(solution.coefficients);
        coefficients.push(profile.coefficients().to_vec());
        profiles.push(Arc::new(profile));
        axes.push(Axis { profile: d, offset: 0.0, scale: 1.0 });
    }
    let cost = normalized_cost * duration.powi(1 - 2 * n as i32);
    let trajectory = Trajectory::new(start_time, duration, profiles, axes, cost)?;
    Ok(Plan { trajectory, formulation, condition, coefficients })
}

// ------------------------------------------------------------------------------ batch

/// The kind of an entry in a batch (its weight varies per plan).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Fixed,
    Natural,
    Weighted,
}

/// Many 1-D plans of one structure: `values[side][i][k]` (value or target of order i of plan
/// k, physical), `weights[side][i][k]` (physical; read for weighted entries only).
pub struct BatchInput<'a> {
    pub order: usize,
    pub kinds: [&'a [Kind]; 2],
    pub durations: &'a [f64],
    /// Per end and derivative order: one value per plan, or a single value for every plan.
    pub values: [&'a [&'a [f64]]; 2],
    /// Like `values`: one weight per plan, or a single weight for every plan.
    pub weights: [&'a [&'a [f64]]; 2],
}

/// Entry k of a per-plan array that may hold a single value broadcast to every plan.
#[inline(always)]
fn per_plan(values: &[f64], k: usize) -> f64 {
    if values.len() == 1 {
        values[0]
    } else {
        values[k]
    }
}

/// Results of a batch: row-major `(plans, 2n)` normalised Bernstein coefficients of the
/// position (physical position units, s in [0, 1]), the criterion (26) per plan (physical),
/// and the condition estimate per plan.
pub struct BatchOutput {
    pub coefficients: Vec<f64>,
    pub cost: Vec<f64>,
    pub condition: Vec<f64>,
}

/// The weight-independent factorisation shared by every plan of a batch with the same
/// structure (which entries are fixed, natural and soft). Per plan only a small stacked
/// least-squares problem `[R_G; sqrt(wbar_j) p_j] w = [-C f; sqrt(wbar_j) (t_j - q_j f)]`
/// remains (QR of the normalised weights' rows on top of the QR factor of the effort rows).
struct BatchGroup {
    n: usize,
    fixed: Vec<usize>,
    weighted: Vec<usize>,
    e_condition: f64,
    ep: DMatrix<f64>,
    nb: DMatrix<f64>,
    r_g: DMatrix<f64>,
    c_f: DMatrix<f64>,
    p_n: DMatrix<f64>,
    p_ep: DMatrix<f64>,
    energy: DMatrix<f64>,
    zy: DMatrix<f64>,
    to_b: Option<DMatrix<f64>>,
}

impl BatchGroup {
    fn new(n: usize, formulation: Formulation, fixed: Vec<usize>, weighted: Vec<usize>) -> Option<BatchGroup> {
        let bases = bases_cache(n);
        let unit: Vec<(usize, f64)> = weighted.iter().map(|i| (*i, 1.0)).collect();
        let (prows, prt) = penalty_rows(n, &unit, &[]);
        let asm = assemble(&bases, formulation, &fixed, &prows, &prt)?;
        let (ep, nb, e_condition) = particular_and_null_space(&asm, &fixed)?;
        let energy_rows = asm.a.rows(0, n).into_owned();
        let penalty = asm.a.rows(n, weighted.len()).into_owned();
        let g = &energy_rows * &nb;
        let (r_g, c_f) = if nb.ncols() == 0 {
            (DMatrix::zeros(0, 0), DMatrix::zeros(0, fixed.len()))
        } else {
            let qr = g.qr();
            let q = qr.q();
            (qr.r(), q.transpose() * (&energy_rows * &ep))
        };
        Some(BatchGroup {
            n,
            p_n: &penalty * &nb,
            p_ep: &penalty * &ep,
            fixed,
            weighted,
            e_condition,
            ep,
            nb,
            r_g,
            c_f,
            energy: asm.energy,
            zy: asm.zy,
            to_b: asm.to_b,
        })
    }

    /// (coefficients, normalised cost, estimate) or None when the estimate fails (then the
    /// caller uses the full solver).
    fn solve(&self, f: &[f64], t: &[f64], wbar: &[f64]) -> Option<(Vec<f64>, f64, f64)> {
        let size = 2 * self.n;
        let nf = self.nb.ncols();
        let fv = DVector::from_column_slice(f);
        let mut y = &self.ep * &fv;
        let mut condition = self.e_condition;
        if nf > 0 {
            let r0 = self.r_g.nrows();
            let p = self.weighted.len();
            let mut m = DMatrix::zeros(r0 + p, nf);
            let mut rhs = DVector::zeros(r0 + p);
            m.rows_mut(0, r0).copy_from(&self.r_g);
            rhs.rows_mut(0, r0).copy_from(&(-(&self.c_f * &fv)));
            let pf = &self.p_ep * &fv;
            for j in 0..p {
                let root = wbar[j].sqrt();
                for c in 0..nf {
                    m[(r0 + j, c)] = root * self.p_n[(j, c)];
                }
                rhs[r0 + j] = root * (t[j] - pf[j]);
            }
            let mut scale = vec![1.0; nf];
            for c in 0..nf {
                let norm = m.column(c).norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    return None;
                }
                scale[c] = 1.0 / norm;
                m.column_mut(c).scale_mut(scale[c]);
            }
            let qr = m.qr();
            let r = qr.r();
            let qtb = qr.q().transpose() * rhs;
            let mut w = r.solve_upper_triangular(&qtb)?;
            let inverse = r.solve_upper_triangular(&DMatrix::identity(nf, nf))?;
            // 1-norm condition of the column-equilibrated factor.
            let norm1 = |x: &DMatrix<f64>| (0..x.ncols()).map(|c| x.column(c).abs().sum()).fold(0.0, f64::max);
            condition = condition.max(norm1(&r) * norm1(&inverse));
            for c in 0..nf {
                w[c] *= scale[c];
            }
            y += &self.nb * w;
        }
        let (mut b, amplification) = match &self.to_b {
            None => (y.iter().copied().collect::<Vec<f64>>(), 1.0),
            Some(to_b) => {
                let b: Vec<f64> = (to_b * &y).iter().copied().collect();
                let row_norm = (0..size).map(|r| to_b.row(r).abs().sum()).fold(0.0, f64::max);
                let y_norm = y.amax();
                let scale = b.iter().chain(f).chain(t).fold(0.0_f64, |a, v| a.max(v.abs()));
                let amplification = if y_norm == 0.0 { 1.0 } else { (y_norm * row_norm / scale).max(1.0) };
                (b, amplification)
            }
        };
        let estimate = condition * amplification;
        if !(estimate <= CONDITION_LIMIT) || b.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let mut z: Vec<f64> = (&self.zy * &y).iter().copied().collect();
        for (c, &idx) in self.fixed.iter().enumerate() {
            z[idx] = f[c];
            if idx == 0 {
                b[0] = f[c];
            } else if idx == self.n {
                b[size - 1] = f[c];
            }
        }
        let mut cost = 0.5 * (&self.energy * &y).norm_squared();
        for (j, &idx) in self.weighted.iter().enumerate() {
            let d = z[idx] - t[j];
            cost += 0.5 * wbar[j] * d * d;
        }
        Some((b, cost, estimate))
    }
}

/// Largest 2n handled by the allocation-free batch kernel (larger orders use [`BatchGroup`]).
const LEAN_SIZE: usize = 24;

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    let mut out = Vec::with_capacity(m.len());
    for r in 0..m.nrows() {
        for c in 0..m.ncols() {
            out.push(m[(r, c)]);
        }
    }
    out
}

/// The allocation-free per-plan kernel of a batch group: the same mathematics as
/// [`BatchGroup::solve`], on stack arrays. The stacked rows `sqrt(wbar_j) p_j` are folded
/// into the QR factor of the effort rows by Givens rotations (coefficients from nalgebra's
/// `GivensRotation::cancel_y`), the standard QR row update.
struct Lean {
    n: usize,
    k: usize,
    p: usize,
    nf: usize,
    r0: usize,
    /// (side, order) of the fixed and soft entries, in the solver's order.
    fixed_entries: Vec<(usize, usize)>,
    weighted_entries: Vec<(usize, usize)>,
    /// Entries natural in this group (a weighted kind must then have weight 0).
    natural_entries: Vec<(usize, usize)>,
    fixed_z: Vec<usize>,
    weighted_z: Vec<usize>,
    e_condition: f64,
    ep: Vec<f64>,
    nb: Vec<f64>,
    r_g: Vec<f64>,
    r_g_colnorm2: Vec<f64>,
    c_f: Vec<f64>,
    p_n: Vec<f64>,
    p_ep: Vec<f64>,
    energy: Vec<f64>,
    zy_weighted: Vec<f64>,
    to_b: Option<(Vec<f64>, f64)>,
}

impl Lean {
    fn new(group: &BatchGroup) -> Option<Lean> {
        let n = group.n;
        let size = 2 * n;
        let nf = group.nb.ncols();
        if size > LEAN_SIZE {
            return None;
        }
        let entry = |z: usize| if z < n { (0, z) } else { (1, z - n) };
        let r_g = row_major(&group.r_g);
        let r0 = group.r_g.nrows().min(nf);
        let r_g_colnorm2 = (0..nf).map(|c| (0..r0).map(|r| group.r_g[(r, c)].powi(2)).sum()).collect();
        let zy_weighted = group.weighted.iter().flat_map(|&i| group.zy.row(i).iter().copied().collect::<Vec<_>>()).collect();
        Some(Lean {
            n,
            k: group.fixed.len(),
            p: group.weighted.len(),
            nf,
            r0,
            fixed_entries: group.fixed.iter().map(|&z| entry(z)).collect(),
            weighted_entries: group.weighted.iter().map(|&z| entry(z)).collect(),
            natural_entries: (0..size)
                .filter(|z| !group.fixed.contains(z) && !group.weighted.contains(z))
                .map(entry)
                .collect(),
            fixed_z: group.fixed.clone(),
            weighted_z: group.weighted.clone(),
            e_condition: group.e_condition,
            ep: row_major(&group.ep),
            nb: row_major(&group.nb),
            r_g: if r0 > 0 { r_g[..r0 * nf].to_vec() } else { vec![] },
            r_g_colnorm2,
            c_f: if r0 > 0 { row_major(&group.c_f)[..r0 * group.fixed.len()].to_vec() } else { vec![] },
            p_n: row_major(&group.p_n),
            p_ep: row_major(&group.p_ep),
            energy: row_major(&group.energy),
            zy_weighted,
            to_b: group.to_b.as_ref().map(|m| {
                let norm = (0..size).map(|r| m.row(r).abs().sum()).fold(0.0, f64::max);
                (row_major(m), norm)
            }),
        })
    }

    /// Plan k of the batch into `out` (2n coefficients); returns (physical cost,
    /// estimate), or None when the plan does not fit this group or fails its estimate.
    fn solve(&self, input: &BatchInput, k: usize, out: &mut [f64], tri: &mut [f64], limit: f64) -> Option<(f64, f64)> {
        // Monomorphised on the array size (small stack arrays, known loop bounds).
        match 2 * self.n {
            0..=4 => self.solve_sized::<4>(input, k, out, tri, limit),
            5..=8 => self.solve_sized::<8>(input, k, out, tri, limit),
            9..=12 => self.solve_sized::<12>(input, k, out, tri, limit),
            _ => self.solve_sized::<LEAN_SIZE>(input, k, out, tri, limit),
        }
    }

    #[inline(always)]
    fn solve_sized<const S: usize>(&self, input: &BatchInput, k: usize, out: &mut [f64], tri: &mut [f64], limit: f64) -> Option<(f64, f64)> {
        let (n, size, nf, p, kk) = (self.n, 2 * self.n, self.nf, self.p, self.k);
        let duration = input.durations[k];
        if !(duration > 0.0 && duration.is_finite()) {
            return None;
        }
        let mut f = [0.0; S];
        let mut t = [0.0; S];
        let mut wbar = [0.0; S];
        // Powers T^0 .. T^(2n-1) of the duration.
        let mut power = [1.0; S];
        for i in 1..size {
            power[i] = power[i - 1] * duration;
        }
        for &(s, i) in &self.natural_entries {
            if input.kinds[s][i] == Kind::Weighted && per_plan(input.weights[s][i], k) != 0.0 {
                return None;
            }
        }
        for (c, &(s, i)) in self.fixed_entries.iter().enumerate() {
            if input.kinds[s][i] == Kind::Weighted && per_plan(input.weights[s][i], k) != f64::INFINITY {
                return None;
            }
            f[c] = per_plan(input.values[s][i], k) * power[i];
            if !f[c].is_finite() {
                return None;
            }
        }
        for (j, &(s, i)) in self.weighted_entries.iter().enumerate() {
            let w = per_plan(input.weights[s][i], k);
            if !(w > 0.0 && w.is_finite()) {
                return None;
            }
            wbar[j] = w * power[2 * n - 1 - 2 * i];
            t[j] = per_plan(input.values[s][i], k) * power[i];
            if !(wbar[j] > 0.0 && wbar[j].is_finite() && t[j].is_finite()) {
                return None;
            }
        }
        // y = ep f (+ nb w).
        let mut y = [0.0; S];
        for r in 0..size {
            let mut v = 0.0;
            for c in 0..kk {
                v += self.ep[r * kk + c] * f[c];
            }
            y[r] = v;
        }
        let mut condition = self.e_condition;
        if nf > 0 {
            let mut scale = [0.0; S];
            for c in 0..nf {
                let mut norm2 = self.r_g_colnorm2[c];
                for j in 0..p {
                    norm2 += wbar[j] * self.p_n[j * nf + c].powi(2);
                }
                if !(norm2 > 0.0) {
                    return None;
                }
                scale[c] = 1.0 / norm2.sqrt();
            }
            // Triangle (nf x nf) and its right-hand side.
            let tri = &mut tri[..nf * nf];
            tri.fill(0.0);
            let mut rhs = [0.0; S];
            for r in 0..self.r0 {
                for c in r..nf {
                    tri[r * nf + c] = self.r_g[r * nf + c] * scale[c];
                }
                let mut v = 0.0;
                for c in 0..kk {
                    v += self.c_f[r * kk + c] * f[c];
                }
                rhs[r] = -v;
            }
            let mut row = [0.0; S];
            for j in 0..p {
                let root = wbar[j].sqrt();
                for c in 0..nf {
                    row[c] = root * self.p_n[j * nf + c] * scale[c];
                }
                let mut pf = 0.0;
                for c in 0..kk {
                    pf += self.p_ep[j * kk + c] * f[c];
                }
                let mut value = root * (t[j] - pf);
                for c in 0..nf {
                    if row[c] == 0.0 {
                        continue;
                    }
                    let pair = nalgebra::Vector2::new(tri[c * nf + c], row[c]);
                    let Some((rotation, _)) = nalgebra::linalg::givens::GivensRotation::cancel_y(&pair) else { continue };
                    let (cs, sn) = (rotation.c(), rotation.s());
                    for cc in c..nf {
                        let (a, b) = (tri[c * nf + cc], row[cc]);
                        tri[c * nf + cc] = cs * a - sn * b;
                        row[cc] = sn * a + cs * b;
                    }
                    let (a, b) = (rhs[c], value);
                    rhs[c] = cs * a - sn * b;
                    value = sn * a + cs * b;
                }
            }
            // Back substitution and the 1-norm condition of the triangle.
            let mut w = [0.0; S];
            for r in (0..nf).rev() {
                let d = tri[r * nf + r];
                if d == 0.0 || !d.is_finite() {
                    return None;
                }
                let mut v = rhs[r];
                for c in r + 1..nf {
                    v -= tri[r * nf + c] * w[c];
                }
                w[r] = v / d;
            }
            let mut norm_t = 0.0_f64;
            let mut norm_inverse = 0.0_f64;
            let mut column = [0.0; S];
            for c in 0..nf {
                norm_t = norm_t.max((0..=c).map(|r| tri[r * nf + c].abs()).sum());
                // Column c of the inverse: solve tri x = e_c.
                for r in (0..nf).rev() {
                    let mut v = if r == c { 1.0 } else { 0.0 };
                    for cc in r + 1..nf {
                        v -= tri[r * nf + cc] * column[cc];
                    }
                    column[r] = v / tri[r * nf + r];
                }
                norm_inverse = norm_inverse.max(column[..nf].iter().map(|v| v.abs()).sum());
            }
            condition = condition.max(norm_t * norm_inverse);
            for c in 0..nf {
                w[c] *= scale[c];
            }
            for r in 0..size {
                let mut v = 0.0;
                for c in 0..nf {
                    v += self.nb[r * nf + c] * w[c];
                }
                y[r] += v;
            }
        }
        let mut amplification = 1.0;
        match &self.to_b {
            None => out[..size].copy_from_slice(&y[..size]),
            Some((to_b, row_norm)) => {
                let mut scale = 0.0_f64;
                for r in 0..size {
                    let mut v = 0.0;
                    for c in 0..size {
                        v += to_b[r * size + c] * y[c];
                    }
                    out[r] = v;
                    scale = scale.max(v.abs());
                }
                for v in f[..kk].iter().chain(&t[..p]) {
                    scale = scale.max(v.abs());
                }
                let y_norm = y[..size].iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                if y_norm > 0.0 {
                    amplification = (y_norm * row_norm / scale).max(1.0);
                }
            }
        }
        let estimate = condition * amplification;
        if !(estimate <= limit) || out[..size].iter().any(|v| !v.is_finite()) {
            return None;
        }
        for (c, &idx) in self.fixed_z.iter().enumerate() {
            if idx == 0 {
                out[0] = f[c];
            } else if idx == n {
                out[size - 1] = f[c];
            }
        }
        let mut cost = 0.0;
        for r in 0..n {
            let mut v = 0.0;
            for c in 0..size {
                v += self.energy[r * size + c] * y[c];
            }
            cost += 0.5 * v * v;
        }
        for j in 0..p {
            let mut z = 0.0;
            for c in 0..size {
                z += self.zy_weighted[j * size + c] * y[c];
            }
            let _ = self.weighted_z[j];
            let d = z - t[j];
            cost += 0.5 * wbar[j] * d * d;
        }
        Some((cost / power[size - 1], estimate))
    }
}

/// One plan of a batch: normalised conditions, data (f, t) and soft weights.
fn batch_plan_data(input: &BatchInput, n: usize, k: usize) -> Result<(Vec<EndData>, Vec<f64>)> {
    let duration = input.durations[k];
    crate::error::require_positive("duration", duration)?;
    let mut ends = Vec::with_capacity(2);
    let mut wbar = Vec::new();
    for (s, side) in [Side::Start, Side::End].into_iter().enumerate() {
        let mut conditions = Vec::with_capacity(n);
        let mut values = Vec::with_capacity(n);
        for i in 0..n {
            let v = per_plan(input.values[s][i], k);
            let c = match input.kinds[s][i] {
                Kind::Fixed => Condition::Fixed,
                Kind::Natural => Condition::Natural,
                Kind::Weighted => {
                    let w = require_weight(&format!("{}.weight", side.entry_name(i)), per_plan(input.weights[s][i], k))?;
                    Condition::Weighted(normalized_weight(w, n, i, duration))
                }
            };
            if !matches!(c, Condition::Natural) && !v.is_finite() {
                return Err(CoreError::invalid(&side.entry_name(i), "finite", v));
            }
            conditions.push(c);
            values.push(vec![v]);
        }
        ends.push(EndData { conditions: EndConditions { conditions, matrix: None }, values, matrix_targets: vec![] });
    }
    for end in &ends {
        for c in &end.conditions.conditions {
            if let Condition::Weighted(w) = c {
                if *w > 0.0 && w.is_finite() {
                    wbar.push(*w);
                }
            }
        }
    }
    Ok((ends, wbar))
}

/// The structure key of a plan: per entry 0 fixed (or weight inf), 1 natural (or weight
/// 0), 2 soft.
fn structure_key(ends: &[EndData]) -> Vec<u8> {
    ends.iter()
        .flat_map(|e| e.conditions.conditions.iter())
        .map(|c| match c {
            Condition::Fixed => 0,
            Condition::Weighted(w) if w.is_infinite() => 0,
            Condition::Natural => 1,
            Condition::Weighted(w) if *w == 0.0 => 1,
            Condition::Weighted(_) => 2,
        })
        .collect()
}

/// The fast path of [`plan_batch`]: one structure (taken from plan 0), allocation-free
/// kernel per plan; plans that do not fit (another structure, a failed estimate) go through
/// the general path. Returns None when the structure is not handled by the kernel.
fn plan_batch_lean(input: &BatchInput, n: usize) -> Result<Option<BatchOutput>> {
    let count = input.durations.len();
    if count == 0 || 2 * n > LEAN_SIZE {
        return Ok(None);
    }
    let prefix = |k: usize| move |e: CoreError| e.with_plan(k);
    let (ends, _) = batch_plan_data(input, n, 0).map_err(prefix(0))?;
    let solver = Solver::new(n, &ends[0].conditions, &ends[1].conditions).map_err(prefix(0))?;
    let key = structure_key(&ends);
    let fixed: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 0).map(|(i, _)| i).collect();
    let weighted: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 2).map(|(i, _)| i).collect();
    let Some(group) = BatchGroup::new(n, solver.formulation(), fixed, weighted) else { return Ok(None) };
    let Some(lean) = Lean::new(&group) else { return Ok(None) };
    let size = 2 * n;
    let mut coefficients = vec![0.0; count * size];
    let mut cost = vec![0.0; count];
    let mut condition = vec![0.0; count];
    let chunk = 1024;
    let failures: Vec<usize> = coefficients
        .par_chunks_mut(chunk * size)
        .zip(cost.par_chunks_mut(chunk))
        .zip(condition.par_chunks_mut(chunk))
        .enumerate()
        .flat_map_iter(|(block, ((coefficients, cost), condition))| {
            let mut failed = Vec::new();
            let mut tri = vec![0.0; LEAN_SIZE * LEAN_SIZE];
            for (i, (c, (j, e))) in coefficients.chunks_mut(size).zip(cost.iter_mut().zip(condition.iter_mut())).enumerate() {
                let k = block * chunk + i;
                match lean.solve(input, k, c, &mut tri, CONDITION_LIMIT) {
                    Some((value, estimate)) => {
                        *j = value;
                        *e = estimate;
                    }
                    None => failed.push(k),
                }
            }
            failed
        })
        .collect();
    for k in failures {
        let (ends, _) = batch_plan_data(input, n, k).map_err(prefix(k))?;
        let duration = input.durations[k];
        let solver = Solver::new(n, &ends[0].conditions, &ends[1].conditions).map_err(prefix(k))?;
        let (mut f, mut t) = (Vec::new(), Vec::new());
        axis_data(n, duration, [&ends[0], &ends[1]], 0, &mut f, &mut t);
        let solution = solver.solve(&f, &t).map_err(prefix(k))?;
        coefficients[k * size..(k + 1) * size].copy_from_slice(&solution.coefficients);
        cost[k] = solution.cost * duration.powi(1 - 2 * n as i32);
        condition[k] = solution.estimate;
    }
    Ok(Some(BatchOutput { coefficients, cost, condition }))
}

/// Plan a batch (in parallel over plans). The first failing plan's error names it.
pub fn plan_batch(input: &BatchInput) -> Result<BatchOutput> {
    let n = require_order(input.order)?;
    let count = input.durations.len();
    for (s, side) in [Side::Start, Side::End].into_iter().enumerate() {
        if input.kinds[s].len() != n || input.values[s].len() != n || input.weights[s].len() != n {
            return Err(CoreError::invalid(side.state_name(), &format!("one entry per derivative order 0..{}", n - 1), input.kinds[s].len()));
        }
        for i in 0..n {
            let fits = |len: usize| len == count || len == 1;
            if !fits(input.values[s][i].len()) || !fits(input.weights[s][i].len()) {
                return Err(CoreError::invalid(
                    &side.entry_name(i),
                    &format!("an array of one value per plan ({count}) or a single value"),
                    format!("{} values", input.values[s][i].len().min(input.weights[s][i].len())),
                ));
            }
        }
    }
    let prefix = |k: usize| move |e: CoreError| e.with_plan(k);
    if let Some(out) = plan_batch_lean(input, n)? {
        return Ok(out);
    }
    // Structures: validated (uniqueness, conditioning) on their first plan, factorised once.
    let keys: Vec<Result<Vec<u8>>> = (0..count)
        .into_par_iter()
        .with_min_len(1024)
        .map(|k| batch_plan_data(input, n, k).map(|(ends, _)| structure_key(&ends)).map_err(prefix(k)))
        .collect();
    let mut groups: HashMap<Vec<u8>, Option<Arc<BatchGroup>>> = HashMap::new();
    let mut plan_keys = Vec::with_capacity(count);
    for (k, key) in keys.into_iter().enumerate() {
        let key = key?;
        if !groups.contains_key(&key) {
            let (ends, _) = batch_plan_data(input, n, k).map_err(prefix(k))?;
            let solver = Solver::new(n, &ends[0].conditions, &ends[1].conditions).map_err(prefix(k))?;
            let fixed: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 0).map(|(i, _)| i).collect();
            let weighted: Vec<usize> = key.iter().enumerate().filter(|(_, c)| **c == 2).map(|(i, _)| i).collect();
            let group = BatchGroup::new(n, solver.formulation(), fixed, weighted).map(Arc::new);
            groups.insert(key.clone(), group);
        }
        plan_keys.push(key);
    }
    let results: Vec<Result<(Vec<f64>, f64, f64)>> = (0..count)
        .into_par_iter()
        .with_min_len(512)
        .map(|k| {
            let (ends, wbar) = batch_plan_data(input, n, k).map_err(prefix(k))?;
            let duration = input.durations[k];
            let (mut f, mut t) = (Vec::new(), Vec::new());
            axis_data(n, duration, [&ends[0], &ends[1]], 0, &mut f, &mut t);
            let fast = groups[&plan_keys[k]].as_ref().and_then(|g| g.solve(&f, &t, &wbar));
            let (b, cost, estimate) = match fast {
                Some(v) => v,
                None => {
                    let solver = Solver::new(n, &ends[0].conditions, &ends[1].conditions).map_err(prefix(k))?;
                    let solution = solver.solve(&f, &t).map_err(prefix(k))?;
                    (solution.coefficients, solution.cost, solution.estimate)
                }
            };
            Ok((b, cost * duration.powi(1 - 2 * n as i32), estimate))
        })
        .collect();
    let mut out = BatchOutput {
        coefficients: Vec::with_capacity(count * 2 * n),
        cost: Vec::with_capacity(count),
        condition: Vec::with_capacity(count),
    };
    for r in results {
        let (c, cost, cond) = r?;
        out.coefficients.extend_from_slice(&c);
        out.cost.push(cost);
        out.condition.push(cond);
    }
    Ok(out)
}

/// Evaluate the nu-th time derivative of many 1-D Bernstein plans (row-major `(plans, N+1)`
/// coefficients over s in [0, 1], durations per plan) at normalised times `s` (in [0, 1]):
/// row-major `(plans, s.len())`.
pub fn evaluate_batch(coefficients: &[f64], degree: usize, durations: &[f64], s: &[f64], nu: usize) -> Result<Vec<f64>> {
    let width = degree + 1;
    if coefficients.len() != durations.len() * width {
        return Err(CoreError::invalid("coefficients", &format!("{} x {width} values", durations.len()), coefficients.len()));
    }
    for x in s {
        if !(*x >= 0.0 && *x <= 1.0) {
            return Err(CoreError::invalid("fraction", "normalised times in [0, 1]", x));
        }
    }
    let mut out = vec![0.0; durations.len() * s.len()];
    out.par_chunks_mut(s.len().max(1))
        .zip(coefficients.par_chunks(width))
        .zip(durations.par_iter())
        .with_min_len(64)
        .for_each(|((o, c), duration)| {
            let p = Bernstein::new(c.to_vec());
            p.evaluate_slice(s, nu, o);
            let scale = duration.powi(-(nu as i32));
            if nu > 0 {
                for v in o.iter_mut() {
                    *v *= scale;
                }
            }
        });
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(conditions: Vec<Condition>, values: Vec<f64>) -> EndData {
        EndData {
            conditions: EndConditions { conditions, matrix: None },
            values: values.into_iter().map(|v| vec![v]).collect(),
            matrix_targets: vec![],
        }
    }

    /// Eq. 30: x = tau^2 (30 + 10 w tau - 15 (2 + w) tau^2 + 6 (2 + w) tau^3) / (12 + w).
    #[test]
    fn equation_30() {
        for w in [0.0, 1.0, 6.0, 12.0, 60.0, 1000.0] {
            let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(w)], vec![0.0, 0.0, 0.0]);
            let stop = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(w)], vec![1.0, 0.0, 0.0]);
            let plan = plan(3, 0.0, 1.0, &start, &stop).unwrap();
            for i in 0..=10 {
                let s = i as f64 / 10.0;
                let exact = s * s * (30.0 + 10.0 * w * s - 15.0 * (2.0 + w) * s * s + 6.0 * (2.0 + w) * s * s * s) / (12.0 + w);
                let mut out = [0.0];
                plan.trajectory.evaluate_at(s, 0, &mut out);
                assert!((out[0] - exact).abs() < 1e-13, "w={w} s={s}: {} vs {exact}", out[0]);
            }
            let cost = 360.0 * (w + 2.0) / (w + 12.0);
            assert!((plan.trajectory.cost() - cost).abs() < 1e-10 * cost, "{} vs {cost}", plan.trajectory.cost());
        }
    }

    /// NOTES.md counter-example: n = 2, velocities fixed at 0, weight w on both positions.
    #[test]
    fn notes_counter_example() {
        for w in [0.5, 24.0, 100.0] {
            let start = end(vec![Condition::Weighted(w), Condition::Fixed], vec![0.0, 0.0]);
            let stop = end(vec![Condition::Weighted(w), Condition::Fixed], vec![1.0, 0.0]);
            let plan = plan(2, 0.0, 1.0, &start, &stop).unwrap();
            let mut out = [0.0];
            plan.trajectory.evaluate_at(0.0, 0, &mut out);
            assert!((out[0] - 12.0 / (w + 24.0)).abs() < 1e-13);
            plan.trajectory.evaluate_at(1.0, 0, &mut out);
            assert!((out[0] - (w + 12.0) / (w + 24.0)).abs() < 1e-13);
        }
    }

    #[test]
    fn ill_posed_is_an_error() {
        let start = end(vec![Condition::Fixed, Condition::Natural, Condition::Natural], vec![0.0, 0.0, 0.0]);
        let stop = end(vec![Condition::Fixed, Condition::Natural, Condition::Natural], vec![1.0, 0.0, 0.0]);
        let error = plan(3, 0.0, 1.0, &start, &stop).unwrap_err();
        assert_eq!(error.kind, ErrorKind::IllPosed);
        assert!(error.message().contains("velocity"), "{}", error.message());
        // Degenerate but unique (2(k+1) = n): minimum snap with position and velocity fixed.
        let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Natural, Condition::Natural], vec![0.0; 4]);
        let stop = end(vec![Condition::Fixed, Condition::Fixed, Condition::Natural, Condition::Natural], vec![1.0, 0.0, 0.0, 0.0]);
        let plan = plan(4, 0.0, 1.0, &start, &stop).unwrap();
        let mut out = [0.0];
        plan.trajectory.evaluate_at(0.3, 0, &mut out);
        assert!((out[0] - (3.0 * 0.09 - 2.0 * 0.027)).abs() < 1e-13);
    }

    #[test]
    fn rational_rank_matches_the_contiguous_rule() {
        for n in 1..=8 {
            for k0 in 0..=n {
                for kt in 0..=n {
                    let a: Vec<bool> = (0..n).map(|i| i < k0).collect();
                    let b: Vec<bool> = (0..n).map(|i| i < kt).collect();
                    let exact = rank_of(n, [&a, &b], [None, None]) == n;
                    assert_eq!(exact, k0 + kt >= n, "n={n} k0={k0} kt={kt}");
                }
            }
        }
    }

    /// Both formulations, and the batch kernels, give the same optimum (order 6, mixed
    /// fixed / natural / weighted entries).
    #[test]
    fn formulations_and_kernels_agree() {
        let n = 6;
        let start = EndConditions {
            conditions: vec![Condition::Fixed, Condition::Weighted(2.0), Condition::Natural, Condition::Fixed, Condition::Natural, Condition::Weighted(0.5)],
            matrix: None,
        };
        let end = EndConditions {
            conditions: vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(8.0), Condition::Natural, Condition::Natural, Condition::Natural],
            matrix: None,
        };
        let solver = Solver::new(n, &start, &end).unwrap();
        // f: fixed (start 0, start 3, end 0, end 1); t: weighted (start 1, start 5, end 2).
        let f = [0.1, -0.5, 1.0, 0.2];
        let t = [0.3, 2.0, -1.0];
        let mut results = Vec::new();
        let bases = bases_cache(n);
        let fixed = vec![0, 3, 6, 7];
        let weighted = vec![(1, 2.0), (5, 0.5), (8, 8.0)];
        let (prows, prt) = penalty_rows(n, &weighted, &[]);
        for formulation in [Formulation::Bernstein, Formulation::Control] {
            let asm = assemble(&bases, formulation, &fixed, &prows, &prt).unwrap();
            let (yf, yt, _) = reduce(&asm, &fixed).unwrap();
            let y = &yf * DVector::from_column_slice(&f) + &yt * DVector::from_column_slice(&t);
            let b: Vec<f64> = match &asm.to_b {
                None => y.iter().copied().collect(),
                Some(m) => (m * &y).iter().copied().collect(),
            };
            results.push(b);
        }
        let solution = solver.solve(&f, &t).unwrap();
        for b in &results {
            for (x, y) in b.iter().zip(&solution.coefficients) {
                assert!((x - y).abs() < 1e-10, "{x} vs {y}");
            }
        }
        // The batch kernels (general group and allocation-free) on the same plan.
        let keyed_fixed = fixed.clone();
        let keyed_weighted: Vec<usize> = weighted.iter().map(|w| w.0).collect();
        for formulation in [Formulation::Bernstein, Formulation::Control] {
            let group = BatchGroup::new(n, formulation, keyed_fixed.clone(), keyed_weighted.clone()).unwrap();
            let (b, cost, _) = group.solve(&f, &t, &[2.0, 0.5, 8.0]).unwrap();
            for (x, y) in b.iter().zip(&solution.coefficients) {
                assert!((x - y).abs() < 1e-10, "{formulation:?}: {x} vs {y}");
            }
            assert!((cost - solution.cost).abs() < 1e-9 * solution.cost);
        }
    }

    #[test]
    fn rejects_bad_weights() {
        let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(-1.0)], vec![0.0; 3]);
        let stop = end(vec![Condition::Fixed, Condition::Fixed, Condition::Natural], vec![1.0, 0.0, 0.0]);
        let e = plan(3, 0.0, 1.0, &start, &stop).unwrap_err();
        assert_eq!(e.argument, "initial[1].weight");
        let start = end(vec![Condition::Fixed, Condition::Fixed, Condition::Weighted(f64::NAN)], vec![0.0; 3]);
        assert!(plan(3, 0.0, 1.0, &start, &stop).is_err());
    }
}

//! The two least-squares formulations (Bernstein/Hermite data and control/Legendre) and the
//! assembly of one reduced problem.

use super::*;

// ------------------------------------------------------------------------------ bases

/// The order-dependent matrices of both formulations (computed once per order).
#[derive(Clone, Debug)]
pub(crate) struct Bases {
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
    pub(crate) fn new(n: usize) -> Bases {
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
        // Control form. Its entries are ratios of factorials up to (2n - 1)!, which overflow
        // (and their reciprocals underflow) float64 beyond n ~ 85: formed in log space.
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

pub(super) struct Assembled {
    /// Least-squares rows (energy, then penalties) in y.
    pub(super) a: DMatrix<f64>,
    /// Targets -> right-hand side of the rows of a.
    pub(super) rt: DMatrix<f64>,
    /// Equality rows in y (fixed entries).
    pub(super) e: DMatrix<f64>,
    /// Whether e is a row selection of the identity (no QR needed).
    pub(super) selection: bool,
    pub(super) to_b: Option<DMatrix<f64>>,
    pub(super) energy: DMatrix<f64>,
    pub(super) zy: DMatrix<f64>,
}

/// (yf, yt, condition) of one formulation.
pub(super) fn reduce(asm: &Assembled, fixed: &[usize]) -> Option<(DMatrix<f64>, DMatrix<f64>, f64)> {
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
pub(super) fn particular_and_null_space(asm: &Assembled, fixed: &[usize]) -> Option<(DMatrix<f64>, DMatrix<f64>, f64)> {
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
pub(super) fn penalty_rows(n: usize, weighted: &[(usize, f64)], matrices: &[(Vec<usize>, Vec<f64>)]) -> (DMatrix<f64>, DMatrix<f64>) {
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

pub(super) fn assemble(bases: &Bases, formulation: Formulation, fixed: &[usize], prows: &DMatrix<f64>, prt: &DMatrix<f64>) -> Option<Assembled> {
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

//! The cached per-structure kernel (control form, small orders) shared by single plans and
//! batches: the weight-independent factorisation and a per-plan solve.

use super::*;

/// `sum_c a[c] b[c]`, summed in order from 0.0 (as the loops it replaces).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut v = 0.0;
    for (x, y) in a.iter().zip(b) {
        v += x * y;
    }
    v
}

/// Largest 2n handled by the allocation-free batch kernel (larger orders use [`BatchGroup`]).
pub(super) const LEAN_SIZE: usize = 24;

pub(super) fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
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
pub(super) struct Lean {
    pub(super) n: usize,
    pub(super) k: usize,
    pub(super) p: usize,
    pub(super) nf: usize,
    pub(super) r0: usize,
    /// (side, order) of the fixed and soft entries, in the solver's order.
    pub(super) fixed_entries: Vec<(usize, usize)>,
    pub(super) weighted_entries: Vec<(usize, usize)>,
    /// Entries natural in this group (a weighted kind must then have weight 0).
    pub(super) natural_entries: Vec<(usize, usize)>,
    pub(super) fixed_z: Vec<usize>,
    pub(super) e_condition: f64,
    pub(super) ep: Vec<f64>,
    pub(super) nb: Vec<f64>,
    pub(super) r_g: Vec<f64>,
    pub(super) r_g_colnorm2: Vec<f64>,
    pub(super) c_f: Vec<f64>,
    pub(super) p_n: Vec<f64>,
    pub(super) p_ep: Vec<f64>,
    pub(super) energy: Vec<f64>,
    pub(super) zy_weighted: Vec<f64>,
    pub(super) to_b: Option<(Vec<f64>, f64)>,
}

impl Lean {
    pub(super) fn new(group: &BatchGroup) -> Option<Lean> {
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
    pub(super) fn solve(&self, input: &BatchInput, k: usize, out: &mut [f64], tri: &mut [f64], limit: f64) -> Option<(f64, f64)> {
        // Monomorphised on the array size (small stack arrays, known loop bounds).
        match 2 * self.n {
            0..=4 => self.solve_sized::<4>(input, k, out, tri, limit),
            5..=8 => self.solve_sized::<8>(input, k, out, tri, limit),
            9..=12 => self.solve_sized::<12>(input, k, out, tri, limit),
            _ => self.solve_sized::<LEAN_SIZE>(input, k, out, tri, limit),
        }
    }

    /// [`Lean::solve`] with stack arrays of `S >= 2n` numbers (one function per size: each
    /// is optimised on its own).
    #[inline(never)]
    pub(super) fn solve_sized<const S: usize>(&self, input: &BatchInput, k: usize, out: &mut [f64], tri: &mut [f64], limit: f64) -> Option<(f64, f64)> {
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
        let f_given = &f[..kk];
        for (v, row) in y[..size].iter_mut().zip(self.ep.chunks_exact(kk.max(1))) {
            *v = dot(row, f_given);
        }
        let mut condition = self.e_condition;
        if nf > 0 {
            let mut scale = [0.0; S];
            for c in 0..nf {
                let mut norm2 = self.r_g_colnorm2[c];
                for (w, row) in wbar[..p].iter().zip(self.p_n.chunks_exact(nf)) {
                    norm2 += w * row[c].powi(2);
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
            for (r, (tri_row, r_g_row)) in tri.chunks_exact_mut(nf).zip(self.r_g.chunks_exact(nf)).take(self.r0).enumerate() {
                for ((t, g), s) in tri_row[r..].iter_mut().zip(&r_g_row[r..]).zip(&scale[r..nf]) {
                    *t = g * s;
                }
            }
            for (v, row) in rhs[..self.r0].iter_mut().zip(self.c_f.chunks_exact(kk.max(1))) {
                *v = -dot(row, f_given);
            }
            let mut row = [0.0; S];
            for j in 0..p {
                let root = wbar[j].sqrt();
                for ((x, a), s) in row[..nf].iter_mut().zip(&self.p_n[j * nf..(j + 1) * nf]).zip(&scale[..nf]) {
                    *x = root * a * s;
                }
                let pf = dot(&self.p_ep[j * kk..(j + 1) * kk], f_given);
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
            for (v, row) in y[..size].iter_mut().zip(self.nb.chunks_exact(nf)) {
                *v += dot(row, &w[..nf]);
            }
        }
        let mut amplification = 1.0;
        match &self.to_b {
            None => out[..size].copy_from_slice(&y[..size]),
            Some((to_b, row_norm)) => {
                let mut scale = 0.0_f64;
                for (o, row) in out[..size].iter_mut().zip(to_b.chunks_exact(size)) {
                    let v = dot(row, &y[..size]);
                    *o = v;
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
        for row in self.energy.chunks_exact(size).take(n) {
            let v = dot(row, &y[..size]);
            cost += 0.5 * v * v;
        }
        for ((row, t), w) in self.zy_weighted.chunks_exact(size).zip(&t[..p]).zip(&wbar[..p]) {
            let d = dot(row, &y[..size]) - t;
            cost += 0.5 * w * d * d;
        }
        Some((cost / power[size - 1], estimate))
    }
}

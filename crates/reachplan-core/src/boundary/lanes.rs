//! The per-plan kernel of the cached factorisation ([`Lean`]) for `L` plans at once: every
//! number of the kernel is one number per plan, every operation the same operation on each, in
//! the same order, so a plan's result does not depend on the plans beside it. A batch solves
//! [`LANES`] consecutive plans per call: their chains of divisions and square roots (the Givens
//! rotations, the back substitution) overlap instead of waiting on each other. A single plan is
//! one lane. A plan that fails a check is marked and left to the general solver.

use super::*;

/// Plans per call of [`Lean::solve_lanes`] in a batch.
pub(super) const LANES: usize = 4;

/// One number per plan.
type Lane<const L: usize> = [f64; L];

/// `sum_c a[c] b[c]` per plan, summed in order from 0.0.
#[inline(always)]
fn dot_lanes<const L: usize>(a: &[f64], b: &[Lane<L>]) -> Lane<L> {
    let mut v = [0.0; L];
    for (x, y) in a.iter().zip(b) {
        for l in 0..L {
            v[l] += x * y[l];
        }
    }
    v
}

/// Row `row` of a row-major matrix with `columns` columns times the vectors `b`.
#[inline(always)]
fn row_dot<const L: usize>(matrix: &[f64], columns: usize, row: usize, b: &[Lane<L>]) -> Lane<L> {
    dot_lanes(&matrix[row * columns..(row + 1) * columns], &b[..columns])
}

impl Lean {
    /// Plan k of the batch into `out` (2n coefficients); returns (physical cost,
    /// estimate), or None when the plan does not fit this group or fails its estimate.
    /// `tri` is scratch of at least n^2 numbers.
    pub(super) fn solve(&self, input: &BatchInput, k: usize, out: &mut [f64], tri: &mut [[f64; 1]], limit: f64) -> Option<(f64, f64)> {
        let mut result = [(0.0, 0.0)];
        let [solved] = self.solve_lanes::<1>(input, k, out, &mut result, tri, limit);
        solved.then_some(result[0])
    }

    /// Plans `k0 .. k0 + L` of the batch into `out` (row-major, 2n coefficients each) and
    /// `results` (physical cost, estimate of each). Returns which plans were solved; the
    /// others do not fit this group or fail their estimate. `tri` is scratch of at least n^2
    /// entries.
    pub(super) fn solve_lanes<const L: usize>(
        &self,
        input: &BatchInput,
        k0: usize,
        out: &mut [f64],
        results: &mut [(f64, f64)],
        tri: &mut [Lane<L>],
        limit: f64,
    ) -> [bool; L] {
        // Monomorphised on the array size (small stack arrays, known loop bounds).
        match 2 * self.n {
            0..=4 => self.solve_lanes_sized::<4, L>(input, k0, out, results, tri, limit),
            5..=8 => self.solve_lanes_sized::<8, L>(input, k0, out, results, tri, limit),
            9..=12 => self.solve_lanes_sized::<12, L>(input, k0, out, results, tri, limit),
            _ => self.solve_lanes_sized::<LEAN_SIZE, L>(input, k0, out, results, tri, limit),
        }
    }

    /// [`Lean::solve_lanes`] with stack arrays of `S >= 2n` numbers per plan (one function per
    /// size and number of lanes: each is optimised on its own).
    #[inline(never)]
    fn solve_lanes_sized<const S: usize, const L: usize>(
        &self,
        input: &BatchInput,
        k0: usize,
        out: &mut [f64],
        results: &mut [(f64, f64)],
        tri: &mut [Lane<L>],
        limit: f64,
    ) -> [bool; L] {
        let zero: Lane<L> = [0.0; L];
        let (n, size, nf, p, kk) = (self.n, 2 * self.n, self.nf, self.p, self.k);
        let mut ok = [true; L];
        let mut duration = zero;
        for l in 0..L {
            duration[l] = input.durations[k0 + l];
            ok[l] &= duration[l] > 0.0 && duration[l].is_finite();
        }
        let mut f = [zero; S];
        let mut t = [zero; S];
        let mut wbar = [zero; S];
        let mut power = [[1.0; L]; S];
        for i in 1..size {
            for l in 0..L {
                power[i][l] = power[i - 1][l] * duration[l];
            }
        }
        for &(s, i) in &self.natural_entries {
            if input.kinds[s][i] == Kind::Weighted {
                for l in 0..L {
                    ok[l] &= per_plan(input.weights[s][i], k0 + l) == 0.0;
                }
            }
        }
        for (c, &(s, i)) in self.fixed_entries.iter().enumerate() {
            for l in 0..L {
                let k = k0 + l;
                if input.kinds[s][i] == Kind::Weighted {
                    ok[l] &= per_plan(input.weights[s][i], k) == f64::INFINITY;
                }
                f[c][l] = per_plan(input.values[s][i], k) * power[i][l];
                ok[l] &= f[c][l].is_finite();
            }
        }
        for (j, &(s, i)) in self.weighted_entries.iter().enumerate() {
            for l in 0..L {
                let k = k0 + l;
                let w = per_plan(input.weights[s][i], k);
                ok[l] &= w > 0.0 && w.is_finite();
                wbar[j][l] = w * power[2 * n - 1 - 2 * i][l];
                t[j][l] = per_plan(input.values[s][i], k) * power[i][l];
                ok[l] &= wbar[j][l] > 0.0 && wbar[j][l].is_finite() && t[j][l].is_finite();
            }
        }
        if !ok.iter().any(|v| *v) {
            return ok;
        }
        // y = ep f (+ nb w).
        let mut y = [zero; S];
        for (r, v) in y[..size].iter_mut().enumerate() {
            *v = row_dot(&self.ep, kk, r, &f);
        }
        let mut condition = [self.e_condition; L];
        if nf > 0 {
            let mut scale = [zero; S];
            for c in 0..nf {
                let mut norm2 = [self.r_g_colnorm2[c]; L];
                for j in 0..p {
                    let a = self.p_n[j * nf + c].powi(2);
                    for l in 0..L {
                        norm2[l] += wbar[j][l] * a;
                    }
                }
                for l in 0..L {
                    ok[l] &= norm2[l] > 0.0;
                    scale[c][l] = 1.0 / norm2[l].sqrt();
                }
            }
            // Triangle (nf x nf) and its right-hand side.
            let tri = &mut tri[..nf * nf];
            tri.fill(zero);
            let mut rhs = [zero; S];
            for r in 0..self.r0 {
                for c in r..nf {
                    for l in 0..L {
                        tri[r * nf + c][l] = self.r_g[r * nf + c] * scale[c][l];
                    }
                }
                let v = row_dot(&self.c_f, kk, r, &f);
                for l in 0..L {
                    rhs[r][l] = -v[l];
                }
            }
            let mut row = [zero; S];
            for j in 0..p {
                let mut root = zero;
                for l in 0..L {
                    root[l] = wbar[j][l].sqrt();
                }
                for c in 0..nf {
                    for l in 0..L {
                        row[c][l] = root[l] * self.p_n[j * nf + c] * scale[c][l];
                    }
                }
                let pf = row_dot(&self.p_ep, kk, j, &f);
                let mut value = zero;
                for l in 0..L {
                    value[l] = root[l] * (t[j][l] - pf[l]);
                }
                for c in 0..nf {
                    // The rotation of nalgebra's `GivensRotation::cancel_y` of (tri[c][c], row[c]),
                    // none where row[c] is zero.
                    let (mut cs, mut sn, mut rotate) = (zero, zero, [false; L]);
                    for l in 0..L {
                        let (a, b) = (tri[c * nf + c][l], row[c][l]);
                        rotate[l] = b != 0.0;
                        let (modulus, sign) = if a >= 0.0 { (a, 1.0) } else { (-a, -1.0) };
                        let denominator = (modulus * modulus + b * b).sqrt();
                        cs[l] = modulus / denominator;
                        sn[l] = -b / (sign * denominator);
                    }
                    for cc in c..nf {
                        for l in 0..L {
                            let (a, b) = (tri[c * nf + cc][l], row[cc][l]);
                            if rotate[l] {
                                tri[c * nf + cc][l] = cs[l] * a - sn[l] * b;
                                row[cc][l] = sn[l] * a + cs[l] * b;
                            }
                        }
                    }
                    for l in 0..L {
                        let (a, b) = (rhs[c][l], value[l]);
                        if rotate[l] {
                            rhs[c][l] = cs[l] * a - sn[l] * b;
                            value[l] = sn[l] * a + cs[l] * b;
                        }
                    }
                }
            }
            // Back substitution and the 1-norm condition of the triangle.
            let mut w = [zero; S];
            for r in (0..nf).rev() {
                for l in 0..L {
                    let d = tri[r * nf + r][l];
                    ok[l] &= d != 0.0 && d.is_finite();
                    let mut v = rhs[r][l];
                    for c in r + 1..nf {
                        v -= tri[r * nf + c][l] * w[c][l];
                    }
                    w[r][l] = v / d;
                }
            }
            for l in 0..L {
                let mut norm_t = 0.0_f64;
                let mut norm_inverse = 0.0_f64;
                let mut column = [0.0; S];
                for c in 0..nf {
                    norm_t = norm_t.max((0..=c).map(|r| tri[r * nf + c][l].abs()).sum());
                    for r in (0..nf).rev() {
                        let mut v = if r == c { 1.0 } else { 0.0 };
                        for cc in r + 1..nf {
                            v -= tri[r * nf + cc][l] * column[cc];
                        }
                        column[r] = v / tri[r * nf + r][l];
                    }
                    norm_inverse = norm_inverse.max(column[..nf].iter().map(|v| v.abs()).sum());
                }
                condition[l] = condition[l].max(norm_t * norm_inverse);
            }
            for c in 0..nf {
                for l in 0..L {
                    w[c][l] *= scale[c][l];
                }
            }
            for (r, v) in y[..size].iter_mut().enumerate() {
                let add = row_dot(&self.nb, nf, r, &w);
                for l in 0..L {
                    v[l] += add[l];
                }
            }
        }
        let mut amplification = [1.0; L];
        match &self.to_b {
            None => {
                for r in 0..size {
                    for l in 0..L {
                        out[l * size + r] = y[r][l];
                    }
                }
            }
            Some((to_b, row_norm)) => {
                let mut scale = zero;
                for r in 0..size {
                    let v = row_dot(to_b, size, r, &y);
                    for l in 0..L {
                        out[l * size + r] = v[l];
                        scale[l] = scale[l].max(v[l].abs());
                    }
                }
                for l in 0..L {
                    for v in f[..kk].iter().chain(&t[..p]) {
                        scale[l] = scale[l].max(v[l].abs());
                    }
                    let y_norm = y[..size].iter().fold(0.0_f64, |a, v| a.max(v[l].abs()));
                    if y_norm > 0.0 {
                        amplification[l] = (y_norm * row_norm / scale[l]).max(1.0);
                    }
                }
            }
        }
        for l in 0..L {
            let estimate = condition[l] * amplification[l];
            ok[l] &= estimate <= limit && out[l * size..(l + 1) * size].iter().all(|v| v.is_finite());
            for (c, &idx) in self.fixed_z.iter().enumerate() {
                if idx == 0 {
                    out[l * size] = f[c][l];
                } else if idx == n {
                    out[l * size + size - 1] = f[c][l];
                }
            }
            results[l].1 = estimate;
        }
        let mut cost = zero;
        for r in 0..n {
            let v = row_dot(&self.energy, size, r, &y);
            for l in 0..L {
                cost[l] += 0.5 * v[l] * v[l];
            }
        }
        for j in 0..p {
            let z = row_dot(&self.zy_weighted, size, j, &y);
            for l in 0..L {
                let d = z[l] - t[j][l];
                cost[l] += 0.5 * wbar[j][l] * d * d;
            }
        }
        for l in 0..L {
            results[l].0 = cost[l] / power[size - 1][l];
        }
        ok
    }
}

//! The exact zero-order-hold discretisation of one axis of the bounded-effort problem, in
//! normalised units (s = t / T in [0, 1], position 0 -> 1, |u| <= `bound`).
//!
//! Unknowns: the states z_k = (x, x', ..., x^(n-1)) at the breakpoints s_0 = 0 < ... < s_K = 1,
//! z_k[i] at index n k + i (n (K + 1) unknowns). The control of piece k (length h_k) is
//! u_k = (z_(k+1)[n-1] - z_k[n-1]) / h_k, so its bound is the well-scaled pair of rows
//! +-(z_(k+1)[n-1] - z_k[n-1]) <= U h_k (a separate, weakly coupled u variable stalls the
//! interior-point method).

use twofloat::TwoFloat;

/// A uniform grid of `intervals` pieces on [0, 1] that contains the `special` points inside
/// (0, 1): uniform points closer than a quarter piece to a special point are dropped. Sorted,
/// strictly increasing, from exactly 0 to exactly 1.
pub(super) fn grid(intervals: usize, special: &[f64]) -> Vec<f64> {
    let step = 1.0 / intervals as f64;
    let inner: Vec<f64> = special.iter().copied().filter(|s| *s > 0.0 && *s < 1.0).collect();
    let mut points: Vec<f64> = (0..=intervals)
        .map(|i| if i == intervals { 1.0 } else { i as f64 * step })
        .filter(|u| {
            *u == 0.0 || *u == 1.0 || inner.iter().all(|s| (u - s).abs() >= 0.25 * step)
        })
        .collect();
    points.extend(&inner);
    points.sort_by(f64::total_cmp);
    points.dedup();
    points
}

/// The exact equality rows of the discrete problem as (row, unknown, value) triplets, and
/// their right-hand side: rows 0..n give z_0 = 0 (rest at the start), rows n..2n give
/// z_K = (1, 0, ..., 0) (rest at the end), and rows 2n + (n-1) k + i, i < n - 1, the exact
/// transition of the chain over piece k:
///
///   z_(k+1)[i] = sum_(j>=i) h^(j-i)/(j-i)! z_k[j] + h^(n-i)/(n-i)! u_k.
///
/// (The transition of z[n-1] is the definition of u_k, so it adds no row.)
pub(super) fn equalities(order: usize, h: &[f64]) -> (Vec<(usize, usize, f64)>, Vec<f64>) {
    let n = order;
    let pieces = h.len();
    let rows = 2 * n + (n - 1) * pieces;
    let inverse_factorial = crate::numerics::inverse_factorials(n);
    let mut triplets = Vec::with_capacity(2 * n + pieces * (n - 1) * (n + 2));
    for i in 0..n {
        triplets.push((i, i, 1.0));
        triplets.push((n + i, n * pieces + i, 1.0));
    }
    for (k, &hk) in h.iter().enumerate() {
        let here = n * k;
        let next = n * (k + 1);
        for i in 0..n - 1 {
            let row = 2 * n + (n - 1) * k + i;
            triplets.push((row, next + i, 1.0));
            let last = hk.powi((n - 1 - i) as i32) * inverse_factorial[n - i];
            for j in i..n {
                let mut value = -hk.powi((j - i) as i32) * inverse_factorial[j - i];
                if j == n - 1 {
                    value += last;
                }
                triplets.push((row, here + j, value));
            }
            triplets.push((row, next + n - 1, -last));
        }
    }
    let mut rhs = vec![0.0; rows];
    rhs[n] = 1.0;
    (triplets, rhs)
}

/// The exact cost 1/2 int (x^(m))^2 ds over each piece as a dense block over its local
/// unknowns w_k = (z_k[m..n-1], z_(k+1)[n-1]): piece k's cost is 1/2 w_k' H_k w_k with
/// H_k = G_k' Q_k G_k, G_k mapping w_k to (z_k[m..n-1], u_k) and the exact moments
/// Q_k[p, q] = h^(p+q+1) / ((p+q+1) p! q!). Returns the blocks, row-major, `size`^2 per
/// piece (size = n - m + 1), and the global unknown of each local one (`size` per piece).
pub(super) fn cost_blocks(order: usize, cost_order: usize, h: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let (n, m) = (order, cost_order);
    let size = n - m + 1;
    let inverse_factorial = crate::numerics::inverse_factorials(size);
    let mut blocks = Vec::with_capacity(h.len() * size * size);
    let mut local = Vec::with_capacity(h.len() * size);
    let mut q = vec![0.0; size * size];
    let mut g = vec![0.0; size * size];
    let mut gq = vec![0.0; size * size];
    for (k, &hk) in h.iter().enumerate() {
        for p in 0..size {
            for r in 0..size {
                let e = (p + r + 1) as i32;
                q[p * size + r] = hk.powi(e) / e as f64 * inverse_factorial[p] * inverse_factorial[r];
            }
        }
        g.iter_mut().for_each(|v| *v = 0.0);
        for p in 0..n - m {
            g[p * size + p] = 1.0;
        }
        g[(n - m) * size + (n - m - 1)] = -1.0 / hk;
        g[(n - m) * size + (n - m)] = 1.0 / hk;
        // H = G' Q G, as (Q G) first.
        for p in 0..size {
            for b in 0..size {
                gq[p * size + b] = (0..size).map(|r| q[p * size + r] * g[r * size + b]).sum();
            }
        }
        for a in 0..size {
            for b in 0..size {
                blocks.push((0..size).map(|p| g[p * size + a] * gq[p * size + b]).sum());
            }
        }
        local.extend((0..n - m).map(|p| n * k + m + p));
        local.push(n * (k + 1) + n - 1);
    }
    (blocks, local)
}

/// The end state of a piecewise-constant control as a linear map: x^(j)(1) =
/// sum_k u_k (a_k^p - b_k^p) / p!, p = n - j, with a_k = 1 - s_k, b_k = 1 - s_(k+1), the
/// difference written as h_k sum_i a_k^i b_k^(p-1-i) (no cancellation). Row-major n x K,
/// each entry computed in double-double.
pub(super) fn end_state_moments(order: usize, breakpoints: &[f64]) -> Vec<TwoFloat> {
    let n = order;
    let pieces = breakpoints.len() - 1;
    let mut moments = vec![TwoFloat::from(0.0); n * pieces];
    for k in 0..pieces {
        let a = TwoFloat::new_sub(1.0, breakpoints[k]);
        let b = TwoFloat::new_sub(1.0, breakpoints[k + 1]);
        let h = TwoFloat::new_sub(breakpoints[k + 1], breakpoints[k]);
        for j in 0..n {
            let p = n - j;
            let mut sum = TwoFloat::from(0.0);
            let mut a_power = TwoFloat::from(1.0);
            for i in 0..p {
                let mut term = a_power;
                for _ in 0..p - 1 - i {
                    term *= b;
                }
                sum += term;
                a_power *= a;
            }
            moments[j * pieces + k] = h * sum / factorial(p);
        }
    }
    moments
}

/// The end state x^(j)(1), j = 0..n-1, of `controls` on the pieces of `moments`, in
/// double-double.
pub(super) fn end_state(order: usize, moments: &[TwoFloat], controls: &[f64]) -> Vec<TwoFloat> {
    let pieces = controls.len();
    (0..order)
        .map(|j| {
            moments[j * pieces..(j + 1) * pieces]
                .iter()
                .zip(controls)
                .fold(TwoFloat::from(0.0), |acc, (m, u)| acc + *m * *u)
        })
        .collect()
}

/// k! as a float (exact for the orders used here).
fn factorial(k: usize) -> f64 {
    f64::from(crate::numerics::factorial_dd(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_contains_the_special_points_and_stays_nearly_uniform() {
        let special = [0.1, 0.30001, 0.5, 0.7];
        let g = grid(100, &special);
        assert_eq!(g[0], 0.0);
        assert_eq!(*g.last().unwrap(), 1.0);
        assert!(g.windows(2).all(|w| w[1] > w[0]));
        for s in special {
            assert!(g.contains(&s));
        }
        // Each special point replaces the uniform point within a quarter piece of it.
        assert_eq!(g.len(), 101);
        let shortest = g.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
        assert!(shortest >= 0.25 / 100.0 - 1e-15);
        // Points outside (0, 1) are ignored.
        assert_eq!(grid(10, &[0.0, 1.0, -0.5]).len(), 11);
    }

    #[test]
    fn transitions_are_the_exact_taylor_shift() {
        // Order 3, one piece of length h with control u from the state (x, v, a):
        // x' = x + v h + a h^2/2 + u h^3/6, v' = v + a h + u h^2/2, a' = a + u h.
        let (n, h, u) = (3usize, 0.3f64, -2.0f64);
        let (x, v, a) = (0.2, -0.7, 1.1);
        let z0 = [x, v, a];
        let z1 = [x + v * h + a * h * h / 2.0 + u * h.powi(3) / 6.0, v + a * h + u * h * h / 2.0, a + u * h];
        let (triplets, _) = equalities(n, &[h]);
        let unknowns: Vec<f64> = z0.iter().chain(&z1).copied().collect();
        let mut residual = vec![0.0; 2 * n + n - 1];
        for (row, col, value) in triplets {
            residual[row] += value * unknowns[col];
        }
        for r in &residual[2 * n..] {
            assert!(r.abs() < 1e-15, "{residual:?}");
        }
    }

    #[test]
    fn cost_block_integrates_the_squared_derivative() {
        // Order 3, cost order 2: x'' on the piece is a + u tau, so the integral over [0, h]
        // of its square is a^2 h + a u h^2 + u^2 h^3 / 3 (exact).
        let (h, a, u) = (0.25f64, 0.8f64, -3.0f64);
        let (blocks, local) = cost_blocks(3, 2, &[h]);
        assert_eq!(local, vec![2, 5]);
        let w = [a, a + u * h];
        let quadratic: f64 = (0..2).map(|i| (0..2).map(|j| w[i] * blocks[i * 2 + j] * w[j]).sum::<f64>()).sum();
        let exact = a * a * h + a * u * h * h + u * u * h.powi(3) / 3.0;
        assert!((quadratic - exact).abs() < 1e-15, "{quadratic} vs {exact}");
    }

    #[test]
    fn end_state_moments_are_the_integrals_of_the_chain() {
        // A constant control 1 on [0, 1] split into two pieces: x^(j)(1) = 1 / (n - j)!.
        let m = end_state_moments(3, &[0.0, 0.4, 1.0]);
        let state = end_state(3, &m, &[1.0, 1.0]);
        let expected = [1.0 / 6.0, 0.5, 1.0];
        for j in 0..3 {
            assert!((f64::from(state[j]) - expected[j]).abs() < 1e-16);
        }
        // On [3/8, 1] alone: x(1) = (5/8)^3 / 6 = 125 / 3072 (to double-double accuracy).
        let m = end_state_moments(3, &[0.0, 0.375, 1.0]);
        let state = end_state(3, &m, &[0.0, 1.0]);
        assert!((state[0] - TwoFloat::from(125.0) / 3072.0).abs() < 1e-30);
    }
}

//! The arc structure of the exact optimum (m = n - 1) and its junction conditions, in
//! normalised units (s = t / T in [0, 1], position 0 -> 1 at rest, |u| <= `bound`).
//!
//! A candidate is a sequence of arcs (kind, duration), the singular control
//! r(s) = sum_k c_k T_k(2 s - 1) (Chebyshev; degree n - 3, the same polynomial on every singular arc) and
//! the initial values psi(0), psi'(0) of the switching function. With psi'' = r - u
//! (docs/bounded-effort.md) the optimum is u = -bound sign(psi) on bang arcs and u = r where
//! psi vanishes identically. The residuals are
//! - the end state x^(k)(1) - (1, 0, ..., 0)_k (n rows, each divided by its scale),
//! - psi = 0 at a switching between two bang arcs, psi = psi' = 0 where a singular arc
//!   starts (divided by the scale of psi), and the durations summing to 1.

use crate::numerics::{dd, dd_divide, factorial_dd, inverse_factorials, TwoFloat};

/// What the control does on an arc.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArcKind {
    /// u = +U.
    Upper,
    /// u = -U.
    Lower,
    /// The singular control u = r(t), strictly inside the bounds.
    Singular,
}

impl ArcKind {
    /// +1, -1 or 0 (singular).
    pub fn sign(self) -> f64 {
        match self {
            ArcKind::Upper => 1.0,
            ArcKind::Lower => -1.0,
            ArcKind::Singular => 0.0,
        }
    }

    /// The name used in the Python API: "upper", "lower", "singular".
    pub fn name(self) -> &'static str {
        match self {
            ArcKind::Upper => "upper",
            ArcKind::Lower => "lower",
            ArcKind::Singular => "singular",
        }
    }
}

/// A candidate optimum of one axis: the unknowns of the junction conditions.
#[derive(Clone, Debug)]
pub struct Candidate {
    pub kinds: Vec<ArcKind>,
    /// durations (one per arc), the Chebyshev coefficients c_0..c_(n-3) of the singular
    /// control r(s) = sum_k c_k T_k(2s - 1), psi(0), psi'(0).
    pub unknowns: Vec<f64>,
}

impl Candidate {
    /// An axis that does not move: one singular arc with r = 0.
    pub fn still(order: usize) -> Self {
        let mut unknowns = vec![1.0];
        unknowns.extend(vec![0.0; coefficient_count(order) + 2]);
        Candidate { kinds: vec![ArcKind::Singular], unknowns }
    }
}

/// One arc of a simulated candidate: its start, duration, kind, the derivatives 0..=D of x
/// at its start (D = n + degree of r) and the Taylor data psi, psi', psi''... at its start.
#[derive(Clone, Debug)]
pub(super) struct SimulatedArc {
    pub start: f64,
    pub duration: f64,
    pub kind: ArcKind,
    pub derivatives: Vec<f64>,
    pub switching: Vec<f64>,
}

/// The number of singular coefficients of order n (the degree of r is n - 3; none for n = 2).
pub(super) fn coefficient_count(order: usize) -> usize {
    order.saturating_sub(2)
}

/// The power coefficients of the Chebyshev polynomials T_0..T_(count-1) (row k: the
/// coefficients of y^0..y^k of T_k, integers, exact in float64 for the degrees used here).
fn chebyshev_powers(count: usize) -> Vec<Vec<f64>> {
    let mut rows: Vec<Vec<f64>> = Vec::with_capacity(count);
    for k in 0..count {
        let row = match k {
            0 => vec![1.0],
            1 => vec![0.0, 1.0],
            _ => {
                // T_k = 2 y T_(k-1) - T_(k-2).
                let mut row = vec![0.0; k + 1];
                for (j, v) in rows[k - 1].iter().enumerate() {
                    row[j + 1] += 2.0 * v;
                }
                for (j, v) in rows[k - 2].iter().enumerate() {
                    row[j] -= v;
                }
                row
            }
        };
        rows.push(row);
    }
    rows
}

/// T_0(y) .. T_(count-1)(y).
pub(super) fn chebyshev_values(y: f64, count: usize) -> Vec<f64> {
    let mut values = Vec::with_capacity(count);
    for k in 0..count {
        values.push(match k {
            0 => 1.0,
            1 => y,
            _ => 2.0 * y * values[k - 1] - values[k - 2],
        });
    }
    values
}

/// The derivatives r^(q)(s), q = 0..count, of r(s) = sum_k c_k T_k(2 s - 1) (a Chebyshev
/// series: its coefficients are well conditioned where powers of 2s - 1 are not, which at
/// order 12 stalled Newton's method), through the power coefficients of the series.
pub(super) fn singular_derivatives(c: &[f64], s: f64) -> Vec<f64> {
    power_derivatives(&power_coefficients(c), s)
}

/// The coefficients a_j of r = sum_j a_j (2s - 1)^j for the Chebyshev coefficients c (computed
/// once per candidate by the callers that evaluate r at many points).
pub(super) fn power_coefficients(c: &[f64]) -> Vec<f64> {
    let table = chebyshev_powers(c.len());
    (0..c.len()).map(|j| c.iter().zip(&table).skip(j).map(|(ck, row)| ck * row[j]).sum()).collect()
}

/// The derivatives r^(q)(s), q = 0..count, of r = sum_k a_k (2s - 1)^k.
pub(super) fn power_derivatives(a: &[f64], s: f64) -> Vec<f64> {
    let y = 2.0 * s - 1.0;
    (0..a.len().max(1))
        .map(|q| {
            let mut total = 0.0;
            for (k, ak) in a.iter().enumerate().skip(q) {
                // d^q/ds^q (2s - 1)^k = 2^q k! / (k - q)! y^(k - q).
                let falling: f64 = ((k - q + 1)..=k).map(|v| v as f64).product();
                total += ak * falling * 2f64.powi(q as i32) * y.powi((k - q) as i32);
            }
            total
        })
        .collect()
}

/// [`power_coefficients`] in double-double (the precise simulation: the Taylor terms of a long
/// singular arc cancel, so r's derivatives at its start must be good beyond float64).
fn power_coefficients_precise(c: &[f64]) -> Vec<TwoFloat> {
    let table = chebyshev_powers(c.len());
    (0..c.len()).map(|j| c.iter().zip(&table).skip(j).fold(dd(0.0), |acc, (ck, row)| acc + dd(*ck) * row[j])).collect()
}

/// [`power_derivatives`] in double-double at a double-double s.
fn power_derivatives_precise(a: &[TwoFloat], s: TwoFloat) -> Vec<TwoFloat> {
    let y = s * 2.0 - 1.0;
    (0..a.len().max(1))
        .map(|q| {
            // Horner in y over k = q..: d^q/ds^q (2s - 1)^k = 2^q k! / (k - q)! y^(k - q).
            let mut total = dd(0.0);
            for k in (q..a.len()).rev() {
                let falling: f64 = ((k - q + 1)..=k).map(|v| v as f64).product();
                total = total * y + a[k] * (falling * 2f64.powi(q as i32));
            }
            total
        })
        .collect()
}

/// Shift Taylor data (derivatives 0..=D at a point) by h: the derivatives 0..count at the
/// point + h.
pub(super) fn shift(derivatives: &[f64], h: f64, count: usize, f: &[f64]) -> Vec<f64> {
    let top = derivatives.len() - 1;
    (0..count)
        .map(|i| {
            let mut acc = 0.0;
            for p in (0..=(top - i)).rev() {
                acc = acc * h + derivatives[i + p] * f[p];
            }
            acc
        })
        .collect()
}

/// [`shift`] in double-double: the Taylor data (double-double, with the inverse factorials
/// in double-double) shifted by h. The end state of a long chain of arcs stays well below
/// float64's rounding of its terms only if the states between arcs are kept in double-double
/// too: rounding x^(n-1) ~ U h to float64 at a junction moves the end position by about
/// 1e-16 U h / (n-1)!, 1e-9 of the distance at order 12.
fn shift_precise(derivatives: &[TwoFloat], h: f64, count: usize, f: &[TwoFloat]) -> Vec<TwoFloat> {
    let top = derivatives.len() - 1;
    (0..count)
        .map(|i| {
            let mut acc = dd(0.0);
            for p in (0..=(top - i)).rev() {
                acc = acc * h + f[p] * derivatives[i + p];
            }
            acc
        })
        .collect()
}

/// The simulated arcs of a candidate and its (unscaled) residuals, grouped as
/// (end-state rows, switching rows, duration-sum row).
pub(super) fn simulate(order: usize, bound: f64, candidate: &Candidate) -> (Vec<SimulatedArc>, Vec<f64>, Vec<f64>, f64) {
    simulate_with(order, bound, candidate, false)
}

/// [`simulate`], with the arc-to-arc shifts in double-double when `precise` (the states of
/// the final trajectory and its end-state check).
pub(super) fn simulate_with(
    order: usize,
    bound: f64,
    candidate: &Candidate,
    precise: bool,
) -> (Vec<SimulatedArc>, Vec<f64>, Vec<f64>, f64) {
    let n = order;
    let arcs = candidate.kinds.len();
    let count = coefficient_count(n);
    let durations = &candidate.unknowns[..arcs];
    let c = &candidate.unknowns[arcs..arcs + count];
    let psi = [candidate.unknowns[arcs + count], candidate.unknowns[arcs + count + 1]];
    let top = n + count.saturating_sub(1);
    let f = inverse_factorials(top + 2);
    let wide: Vec<TwoFloat> =
        if precise { (0..top + 3).map(|k| dd_divide(dd(1.0), factorial_dd(k))).collect() } else { Vec::new() };
    let mut state = vec![0.0; n];
    let mut switching = psi.to_vec();
    // The double-double states and switching data between arcs (precise only).
    let mut state_dd = vec![dd(0.0); n];
    let mut switching_dd: Vec<TwoFloat> = psi.iter().map(|v| dd(*v)).collect();
    let mut start_dd = dd(0.0);
    let powers = power_coefficients(c);
    let powers_precise = if precise { power_coefficients_precise(c) } else { Vec::new() };
    let mut start = 0.0;
    let mut simulated = Vec::with_capacity(arcs);
    let mut switch_rows = Vec::new();
    for (j, kind) in candidate.kinds.iter().enumerate() {
        let r = if count > 0 { power_derivatives(&powers, start) } else { vec![0.0] };
        let mut derivatives = state.clone();
        derivatives.resize(top + 1, 0.0);
        let mut psi_data = switching.clone();
        match kind {
            ArcKind::Singular => {
                derivatives[n..n + r.len()].copy_from_slice(&r);
                psi_data.push(0.0);
            }
            _ => {
                derivatives[n] = kind.sign() * bound;
                let mut w = r.clone();
                w[0] -= kind.sign() * bound;
                psi_data.extend(w);
            }
        }
        let h = durations[j];
        if precise {
            // The control's Taylor data in double-double: +-U, or r's derivatives at the start.
            let r_wide: Vec<TwoFloat> = if count > 0 { power_derivatives_precise(&powers_precise, start_dd) } else { vec![dd(0.0)] };
            let control: Vec<TwoFloat> = match kind {
                ArcKind::Singular if count > 0 => r_wide.clone(),
                ArcKind::Singular => vec![dd(0.0)],
                _ => {
                    let mut v = vec![dd(kind.sign() * bound)];
                    v.resize(top + 1 - n, dd(0.0));
                    v
                }
            };
            let mut wide_derivatives = state_dd.clone();
            wide_derivatives.extend(control.iter().copied());
            wide_derivatives.resize(top + 1, dd(0.0));
            let mut wide_psi = switching_dd.clone();
            match kind {
                ArcKind::Singular => wide_psi.push(dd(0.0)),
                _ => {
                    wide_psi.extend(r_wide.iter().enumerate().map(|(q, v)| if q == 0 { *v - kind.sign() * bound } else { *v }));
                }
            }
            start_dd += h;
            state_dd = shift_precise(&wide_derivatives, h, n, &wide);
            switching_dd = shift_precise(&wide_psi, h, 2, &wide);
            state = state_dd.iter().map(|v| f64::from(*v)).collect();
            switching = switching_dd.iter().map(|v| f64::from(*v)).collect();
        } else {
            state = shift(&derivatives, h, n, &f);
            switching = shift(&psi_data, h, 2, &f);
        }
        simulated.push(SimulatedArc { start, duration: h, kind: *kind, derivatives, switching: psi_data });
        start += h;
        if let Some(next) = candidate.kinds.get(j + 1) {
            match (kind, next) {
                (_, ArcKind::Singular) => switch_rows.extend([switching[0], switching[1]]),
                (ArcKind::Singular, _) => {}
                _ => switch_rows.push(switching[0]),
            }
        }
    }
    let mut end_rows = state;
    end_rows[0] = if precise { f64::from(state_dd[0] - 1.0) } else { end_rows[0] - 1.0 };
    let sum = if precise {
        f64::from(durations.iter().fold(dd(-1.0), |acc, d| acc + *d))
    } else {
        durations.iter().sum::<f64>() - 1.0
    };
    (simulated, end_rows, switch_rows, sum)
}

/// The scales of the residual groups: per state order the largest |x^(k)| at the arc ends,
/// and the largest |psi| / |psi'| times the arc durations (at least tiny positive values).
pub(super) fn scales(order: usize, arcs: &[SimulatedArc]) -> (Vec<f64>, f64, f64) {
    let mut state = vec![f64::MIN_POSITIVE; order];
    state[0] = 1.0;
    let (mut psi, mut slope) = (f64::MIN_POSITIVE, f64::MIN_POSITIVE);
    let longest = arcs.iter().map(|a| a.switching.len()).max().unwrap_or(order);
    let f = inverse_factorials(longest + 1);
    let g = inverse_factorials(arcs.iter().map(|a| a.derivatives.len()).max().unwrap_or(order) + 1);
    for arc in arcs {
        let h = arc.duration.abs();
        for (k, s) in state.iter_mut().enumerate() {
            // A bound of |x^(k)| over the arc: sum_p |x^(k+p)(start)| h^p / p!.
            let top = arc.derivatives.len() - 1;
            let bound = (0..=(top - k)).rev().fold(0.0, |acc, p| acc * h + arc.derivatives[k + p].abs() * g[p]);
            *s = s.max(bound);
        }
        let mut p = 0.0f64;
        let mut q = 0.0f64;
        for (i, v) in arc.switching.iter().enumerate() {
            p = p.max(v.abs() * h.powi(i as i32) * f[i]);
            if i > 0 {
                q = q.max(v.abs() * h.powi(i as i32 - 1) * f[i - 1]);
            }
        }
        psi = psi.max(p);
        slope = slope.max(q);
    }
    (state, psi, slope)
}

/// The scales of the residual rows of a candidate (see [`scales`]).
#[derive(Clone, Debug)]
pub(super) struct RowScales {
    state: Vec<f64>,
    psi: f64,
    slope: f64,
}

/// The row scales of a candidate.
pub(super) fn row_scales(order: usize, bound: f64, candidate: &Candidate) -> RowScales {
    let (arcs, _, _, _) = simulate(order, bound, candidate);
    let (state, psi, slope) = scales(order, &arcs);
    RowScales { state, psi, slope }
}

/// The residual vector of a candidate (see the module docs), each row divided by its scale
/// in `scales` (fixed while a Jacobian is formed: row scaling does not change a Newton step).
///
/// The simulation is in double-double when `precise` (the float64 chain of arcs rounds the end
/// state to 1e-12 of its scale from order 6, the contract's size, and to about 1e-10 at 12).
pub(super) fn residuals_with(order: usize, bound: f64, candidate: &Candidate, scales: &RowScales, precise: bool) -> Vec<f64> {
    let (_, end_rows, switch_rows, sum) = simulate_with(order, bound, candidate, precise);
    let mut out: Vec<f64> = end_rows.iter().zip(&scales.state).map(|(r, s)| r / s).collect();
    // Rows alternate psi / psi' only at singular entries; scale each by the matching scale.
    let mut index = 0;
    for (j, kind) in candidate.kinds.iter().enumerate().take(candidate.kinds.len().saturating_sub(1)) {
        let next = candidate.kinds[j + 1];
        match (kind, next) {
            (_, ArcKind::Singular) => {
                out.push(switch_rows[index] / scales.psi);
                out.push(switch_rows[index + 1] / scales.slope);
                index += 2;
            }
            (ArcKind::Singular, _) => {}
            _ => {
                out.push(switch_rows[index] / scales.psi);
                index += 1;
            }
        }
    }
    out.push(sum);
    out
}

/// The largest violation of the optimality conditions (Pontryagin's principle, sufficient
/// here: the problem is convex): a negative duration, psi of the wrong sign on a bang arc
/// (as a fraction of the scale of psi) or |r| above the bound on a singular arc (as a
/// fraction of the bound). Sampled at 64 points per arc and its ends.
pub(super) fn violation(order: usize, bound: f64, candidate: &Candidate) -> f64 {
    let (arcs, _, _, _) = simulate(order, bound, candidate);
    let (_, psi_scale, _) = scales(order, &arcs);
    let count = coefficient_count(order);
    let powers = power_coefficients(&candidate.unknowns[arcs.len()..arcs.len() + count]);
    let f = inverse_factorials(order + count + 2);
    let mut worst = 0.0f64;
    for arc in &arcs {
        if arc.duration <= 0.0 {
            worst = worst.max(1.0);
            continue;
        }
        for i in 0..=64 {
            let h = arc.duration * i as f64 / 64.0;
            match arc.kind {
                ArcKind::Singular => {
                    let r = if count > 0 { power_derivatives(&powers, arc.start + h)[0] } else { 0.0 };
                    worst = worst.max(r.abs() / bound - 1.0);
                }
                kind => {
                    let psi = shift(&arc.switching, h, 1, &f)[0];
                    worst = worst.max(kind.sign() * psi / psi_scale);
                }
            }
        }
    }
    worst
}

/// 1/2 int (x^(m))^2 ds over every arc, in closed form: per arc the Taylor coefficients of
/// x^(m) about its centre, integrated term by term (odd powers vanish).
pub(super) fn half_squared_integral(cost_order: usize, arcs: &[SimulatedArc]) -> f64 {
    let mut total = 0.0;
    for arc in arcs {
        let top = arc.derivatives.len() - 1;
        let f = inverse_factorials(top + 1);
        let w = 0.5 * arc.duration;
        let centre = shift(&arc.derivatives, w, top + 1, &f);
        let d: Vec<f64> = (cost_order..=top).map(|k| centre[k] * f[k - cost_order]).collect();
        for (p, dp) in d.iter().enumerate() {
            for (q, dq) in d.iter().enumerate() {
                if (p + q) % 2 == 0 {
                    let e = (p + q + 1) as i32;
                    total += dp * dq * 2.0 * w.powi(e) / e as f64;
                }
            }
        }
    }
    0.5 * total
}

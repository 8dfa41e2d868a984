//! Many 1-D plans of one structure at once, and their evaluation.

use super::*;

// ------------------------------------------------------------------------------ batch

/// The kind of an entry in a batch (its weight varies per plan).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A hard condition: the derivative equals its value.
    Fixed,
    /// Free, settled by the optimisation.
    Natural,
    /// The soft penalty `1/2 w (x^(i) - target)^2` with a weight per plan.
    Weighted,
}

/// Many 1-D plans of one structure: `values[side][i][k]` (value or target of order i of plan
/// k, physical), `weights[side][i][k]` (physical; read for weighted entries only).
pub struct BatchInput<'a> {
    /// The order n of the criterion, 1..=[`MAX_ORDER`](crate::minimum_effort::MAX_ORDER).
    pub order: usize,
    /// Per end (start, end): the kind of each derivative order 0..n-1 (n entries each).
    pub kinds: [&'a [Kind]; 2],
    /// Movement time T of each plan, s (the number of plans is its length).
    pub durations: &'a [f64],
    /// Per end and derivative order: one value per plan, or a single value for every plan.
    pub values: [&'a [&'a [f64]]; 2],
    /// Like `values`: one weight per plan, or a single weight for every plan.
    pub weights: [&'a [&'a [f64]]; 2],
}

/// Entry k of a per-plan array that may hold a single value broadcast to every plan.
#[inline(always)]
pub(super) fn per_plan(values: &[f64], k: usize) -> f64 {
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
    /// Row-major `(plans, 2n)`: the Bernstein coefficients of each plan's position over s.
    pub coefficients: Vec<f64>,
    /// The value of criterion (26) of each plan, physical units.
    pub cost: Vec<f64>,
    /// The condition estimate of each plan's least-squares problem.
    pub condition: Vec<f64>,
}

/// The weight-independent factorisation shared by every plan of a batch with the same
/// structure (which entries are fixed, natural and soft). Per plan only a small stacked
/// least-squares problem `[R_G; sqrt(wbar_j) p_j] w = [-C f; sqrt(wbar_j) (t_j - q_j f)]`
/// remains (QR of the normalised weights' rows on top of the QR factor of the effort rows).
pub(super) struct BatchGroup {
    pub(super) n: usize,
    pub(super) fixed: Vec<usize>,
    pub(super) weighted: Vec<usize>,
    pub(super) e_condition: f64,
    pub(super) ep: DMatrix<f64>,
    pub(super) nb: DMatrix<f64>,
    pub(super) r_g: DMatrix<f64>,
    pub(super) c_f: DMatrix<f64>,
    pub(super) p_n: DMatrix<f64>,
    pub(super) p_ep: DMatrix<f64>,
    pub(super) energy: DMatrix<f64>,
    pub(super) zy: DMatrix<f64>,
    pub(super) to_b: Option<DMatrix<f64>>,
}

impl BatchGroup {
    pub(super) fn new(n: usize, formulation: Formulation, fixed: Vec<usize>, weighted: Vec<usize>) -> Option<BatchGroup> {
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
    pub(super) fn solve(&self, f: &[f64], t: &[f64], wbar: &[f64]) -> Option<(Vec<f64>, f64, f64)> {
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

/// One plan of a batch: normalised conditions, data (f, t) and soft weights.
pub(super) fn batch_plan_data(input: &BatchInput, n: usize, k: usize) -> Result<(Vec<EndData>, Vec<f64>)> {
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
            values.push(smallvec::smallvec![v]);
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
pub(super) fn structure_key(ends: &[EndData]) -> Vec<u8> {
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

/// The cached-kernel solve of [`plan_batch`]: one structure (taken from plan 0), allocation-free
/// kernel per plan; plans that do not fit (another structure, a failed estimate) go through
/// the general path. Returns None when the structure is not handled by the kernel.
pub(super) fn plan_batch_lean(input: &BatchInput, n: usize) -> Result<Option<BatchOutput>> {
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
            let mut tri = vec![[0.0; 1]; LEAN_SIZE * LEAN_SIZE];
            let mut tri_lanes = vec![[0.0; LANES]; LEAN_SIZE * LEAN_SIZE];
            let mut results = [(0.0, 0.0); LANES];
            let plans = cost.len();
            let mut i = 0;
            while i + LANES <= plans {
                let k0 = block * chunk + i;
                let solved = lean.solve_lanes::<LANES>(input, k0, &mut coefficients[i * size..(i + LANES) * size], &mut results, &mut tri_lanes, CONDITION_LIMIT);
                for (l, solved) in solved.into_iter().enumerate() {
                    if solved {
                        (cost[i + l], condition[i + l]) = results[l];
                    } else {
                        failed.push(k0 + l);
                    }
                }
                i += LANES;
            }
            // The last plans of the block, one at a time.
            for i in i..plans {
                let k = block * chunk + i;
                match lean.solve(input, k, &mut coefficients[i * size..(i + 1) * size], &mut tri, CONDITION_LIMIT) {
                    Some((value, estimate)) => (cost[i], condition[i]) = (value, estimate),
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
    let width = degree.saturating_add(1);
    if durations.len().checked_mul(width) != Some(coefficients.len()) {
        return Err(CoreError::invalid("coefficients", &format!("{} x {width} values", durations.len()), coefficients.len()));
    }
    if durations.len().checked_mul(s.len()).filter(|total| *total <= crate::error::MAX_SAMPLES).is_none() {
        return Err(CoreError::new(
            ErrorKind::TooLarge,
            "fraction",
            format!("at most {} samples in all (plans x fractions)", crate::error::MAX_SAMPLES),
            format!("{} x {}", durations.len(), s.len()),
        ));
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
            let scale = duration.powi(-i32::try_from(nu).unwrap_or(i32::MAX));
            if nu > 0 {
                for v in o.iter_mut() {
                    *v *= scale;
                }
            }
        });
    Ok(out)
}

/// One boundary entry of a batch: every array holds one value per plan or a single value for
/// every plan.
#[derive(Clone, Copy, Debug)]
pub enum BatchEntry<'a> {
    /// Fixed values.
    Value(&'a [f64]),
    /// Free.
    Natural,
    /// Soft: targets and weights (physical, or normalised `wbar` when `normalized`).
    Weighted {
        /// The target of the penalty, one per plan or a single one.
        target: &'a [f64],
        /// The weight (>= 0; 0 = natural, inf = fixed), one per plan or a single one.
        weight: &'a [f64],
        /// Whether `weight` is the normalised `wbar_i = w_i T^(2n-1-2i)`.
        normalized: bool,
    },
}

/// `plan_batch(start, end, duration, order, initial, final, start_time)` as plain values.
/// `entries[side]` lists the position and then derivatives 1, 2, ...; missing trailing
/// derivatives are fixed at 0.
#[derive(Clone, Debug)]
pub struct BatchRequest<'a> {
    /// The integer order n of the criterion, 1..=[`MAX_ORDER`](crate::minimum_effort::MAX_ORDER).
    pub order: usize,
    /// Movement time T, s: one per plan or a single one.
    pub durations: &'a [f64],
    /// Time of the start, s: one per plan or a single one.
    pub start_times: &'a [f64],
    /// Per end (start, end): the position entry and then derivatives 1, 2, ... (at most n).
    pub entries: [Vec<BatchEntry<'a>>; 2],
}

/// A planned batch: the solutions, the per-plan durations and start times (broadcast), and the
/// normalised weights per soft entry name (one per plan).
pub struct BatchPlan {
    /// The order n of the criterion.
    pub order: usize,
    /// The coefficients, costs and condition estimates of every plan.
    pub output: BatchOutput,
    /// Movement time T of each plan, s (broadcast to one per plan).
    pub durations: Vec<f64>,
    /// Time of the start of each plan, s (broadcast to one per plan).
    pub start_times: Vec<f64>,
    /// The normalised weights `wbar` of each soft entry by name (`"initial[1]"`, ...), one per
    /// plan.
    pub weights: Vec<(String, Vec<f64>)>,
}

/// Plan a batch: every check, the normalised weights, the solves.
pub fn plan_batch_request(request: &BatchRequest) -> Result<BatchPlan> {
    let n = require_order(request.order)?;
    let mut count = 1usize;
    let mut lengths: Vec<(String, usize)> = vec![("duration".into(), request.durations.len()), ("start_time".into(), request.start_times.len())];
    for (s, side) in [Side::Start, Side::End].into_iter().enumerate() {
        if request.entries[s].len() > n {
            return Err(CoreError::invalid(
                side.state_name(),
                format!("at most order - 1 = {} derivatives", n - 1),
                format!("{} entries", request.entries[s].len().saturating_sub(1)),
            ));
        }
        for (i, entry) in request.entries[s].iter().enumerate() {
            let name = side.entry_name(i);
            match entry {
                BatchEntry::Value(v) => lengths.push((name, v.len())),
                BatchEntry::Natural => {}
                BatchEntry::Weighted { target, weight, .. } => {
                    lengths.push((format!("{name}.target"), target.len()));
                    lengths.push((format!("{name}.weight"), weight.len()));
                }
            }
        }
    }
    for (_, len) in &lengths {
        if *len != 1 {
            count = count.max(*len);
        }
    }
    for (name, len) in &lengths {
        if *len != 1 && *len != count {
            return Err(CoreError::invalid(name, format!("a single value or one value per plan ({count})"), format!("{len} values")));
        }
        if *len == 0 {
            return Err(CoreError::invalid(name, "a single value or one value per plan", "an empty array"));
        }
    }
    if count > MAX_BATCH_PLANS {
        return Err(CoreError::new(ErrorKind::TooLarge, "duration", format!("at most {MAX_BATCH_PLANS} plans"), count));
    }
    let broadcast = |v: &[f64]| if v.len() == 1 { vec![v[0]; count] } else { v.to_vec() };
    let durations = broadcast(request.durations);
    let start_times = broadcast(request.start_times);
    for (k, d) in durations.iter().enumerate() {
        crate::error::require_positive("duration", *d).map_err(|e| e.with_plan(k))?;
    }
    for (k, t) in start_times.iter().enumerate() {
        crate::error::require_finite("start_time", *t).map_err(|e| e.with_plan(k))?;
    }
    let zero = [0.0];
    let mut kinds: [Vec<Kind>; 2] = [Vec::with_capacity(n), Vec::with_capacity(n)];
    let mut values: [Vec<Vec<f64>>; 2] = [Vec::new(), Vec::new()];
    let mut weights: [Vec<Vec<f64>>; 2] = [Vec::new(), Vec::new()];
    let mut reported = Vec::new();
    for (s, side) in [Side::Start, Side::End].into_iter().enumerate() {
        for i in 0..n {
            let name = side.entry_name(i);
            let entry = request.entries[s].get(i).copied().unwrap_or(BatchEntry::Value(&zero));
            match entry {
                BatchEntry::Value(v) => {
                    if let Some((k, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                        return Err(CoreError::invalid(&name, "a finite value", x).with_plan(k));
                    }
                    kinds[s].push(Kind::Fixed);
                    values[s].push(v.to_vec());
                    weights[s].push(vec![0.0]);
                }
                BatchEntry::Natural => {
                    kinds[s].push(Kind::Natural);
                    values[s].push(vec![0.0]);
                    weights[s].push(vec![0.0]);
                }
                BatchEntry::Weighted { target, weight, normalized } => {
                    if let Some((k, x)) = target.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                        return Err(CoreError::invalid(&format!("{name}.target"), "a finite target", x).with_plan(k));
                    }
                    let weight_name = format!("{name}.weight");
                    let (physical, wbar) = batch_weights(&weight_name, weight, normalized, n, i, &durations)?;
                    kinds[s].push(Kind::Weighted);
                    values[s].push(target.to_vec());
                    weights[s].push(physical);
                    reported.push((name, wbar));
                }
            }
        }
    }
    let value_slices: [Vec<&[f64]>; 2] = [values[0].iter().map(|v| v.as_slice()).collect(), values[1].iter().map(|v| v.as_slice()).collect()];
    let weight_slices: [Vec<&[f64]>; 2] = [weights[0].iter().map(|v| v.as_slice()).collect(), weights[1].iter().map(|v| v.as_slice()).collect()];
    let input = BatchInput {
        order: n,
        kinds: [&kinds[0], &kinds[1]],
        durations: &durations,
        values: [&value_slices[0], &value_slices[1]],
        weights: [&weight_slices[0], &weight_slices[1]],
    };
    let output = plan_batch(&input)?;
    Ok(BatchPlan { order: n, output, durations, start_times, weights: reported })
}

/// The physical and normalised weights of one weighted entry of every plan (`weight`: one
/// value per plan or a single one), checked as [`Weight::check`](crate::request::Weight::check)
/// and [`Weight::both`](crate::request::Weight::both) check them; in parallel over blocks of
/// plans, the error of the first failing plan.
fn batch_weights(name: &str, weight: &[f64], normalized: bool, n: usize, i: usize, durations: &[f64]) -> Result<(Vec<f64>, Vec<f64>)> {
    let count = durations.len();
    let pair = |k: usize| -> Result<(f64, f64)> {
        let given = if weight.len() == 1 { weight[0] } else { weight[k] };
        let given = if normalized { crate::request::Weight::Normalized(given) } else { crate::request::Weight::Physical(given) };
        given.check(name)?;
        given.both(name, n, i, durations[k])
    };
    let (mut physical, mut wbar) = (vec![0.0; count], vec![0.0; count]);
    const BLOCK: usize = 4096;
    let first_failure = physical
        .par_chunks_mut(BLOCK)
        .zip(wbar.par_chunks_mut(BLOCK))
        .enumerate()
        .filter_map(|(block, (physical, wbar))| {
            for (j, (p, w)) in physical.iter_mut().zip(wbar.iter_mut()).enumerate() {
                let k = block * BLOCK + j;
                match pair(k) {
                    Ok((a, b)) => (*p, *w) = (a, b),
                    Err(error) => return Some((k, error)),
                }
            }
            None
        })
        .min_by_key(|(k, _)| *k);
    match first_failure {
        Some((k, error)) => Err(error.with_plan(k)),
        None => Ok((physical, wbar)),
    }
}

/// Largest number of plans in one batch.
pub const MAX_BATCH_PLANS: usize = 1 << 26;

/// The nu-th time derivative of every plan of a batch at the times `t` (s, absolute), with the
/// convention of every trajectory (the boundary state outside each plan's movement, NaN at NaN
/// times): row-major `(plans, t.len())`. A plan whose parts disagree (its fields are public:
/// an order outside 1..=[`MAX_ORDER`](crate::minimum_effort::MAX_ORDER), or not one start
/// time, one cost and 2n coefficients per duration) is an InvalidArgument error (argument
/// `plan`).
pub fn evaluate_batch_at(plan: &BatchPlan, t: &[f64], nu: usize) -> Result<Vec<f64>> {
    let count = plan.durations.len();
    require_order(plan.order).map_err(|e| e.within("plan."))?;
    let width = 2 * plan.order;
    let consistent = plan.start_times.len() == count
        && plan.output.cost.len() == count
        && count.checked_mul(width) == Some(plan.output.coefficients.len());
    if !consistent {
        return Err(CoreError::invalid(
            "plan",
            format!("a plan with one start time, one cost and 2n = {width} coefficients per duration ({count})"),
            format!(
                "{} start times, {} costs and {} coefficients",
                plan.start_times.len(),
                plan.output.cost.len(),
                plan.output.coefficients.len()
            ),
        ));
    }
    let total = count.checked_mul(t.len()).filter(|v| *v <= crate::error::MAX_SAMPLES);
    let Some(total) = total else {
        return Err(CoreError::new(
            ErrorKind::TooLarge,
            "t",
            format!("at most {} samples in all (plans x times)", crate::error::MAX_SAMPLES),
            format!("{count} x {}", t.len()),
        ));
    };
    let mut out = vec![0.0; total];
    let results: Vec<Result<()>> = out
        .par_chunks_mut(t.len().max(1))
        .zip(plan.output.coefficients.par_chunks(width))
        .enumerate()
        .with_min_len(16)
        .map(|(k, (o, c))| {
            let profile: Arc<dyn NormalizedProfile> = Arc::new(Bernstein::new(c.to_vec()));
            let trajectory = Trajectory::new(plan.start_times[k], plan.durations[k], vec![profile], vec![Axis { profile: 0, offset: 0.0, scale: 1.0 }], plan.output.cost[k])?;
            trajectory.evaluate(t, nu, o)
        })
        .collect();
    for r in results {
        r?;
    }
    Ok(out)
}

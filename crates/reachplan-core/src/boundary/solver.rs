//! The solver of one problem structure and the physical plans built on it.

use super::*;

/// Condition estimate (2-norm, after column equilibration) below which the control form is
/// preferred to the Bernstein form (its effort |a|^2 has no cancellation).
pub const GOOD_CONDITION: f64 = 1e6;
/// Largest accepted condition estimate: above it the plan raises `IllConditioned`. With a
/// backward-stable solve the relative error of the boundary data is about
/// `condition * 1e-16`, so this bound keeps it below ~1e-6 in the worst case; the tested
/// contract (docs/boundary-conditions.md) is much tighter where the estimate is small.
pub const CONDITION_LIMIT: f64 = 1e8;
// ------------------------------------------------------------------------------ solver

/// One factorised formulation: y = yf f + yt t, b = to_b y.
#[derive(Clone, Debug)]
pub(super) struct Factorized {
    pub(super) formulation: Formulation,
    pub(super) condition: f64,
    pub(super) yf: DMatrix<f64>,
    pub(super) yt: DMatrix<f64>,
    /// None when y already is b (Bernstein form).
    pub(super) to_b: Option<DMatrix<f64>>,
    /// Energy rows in y: the effort integral is |energy y|^2 (no cancellation through b).
    pub(super) energy: DMatrix<f64>,
    /// z = zy y: boundary derivatives from y.
    pub(super) zy: DMatrix<f64>,
}

/// The optimum of one axis in normalised units.
#[derive(Clone, Debug)]
pub(crate) struct Solution {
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
pub(crate) struct Solver {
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

pub(super) fn describe(start: &EndConditions, end: &EndConditions) -> String {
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

pub(super) fn ill_conditioned(n: usize, description: &str, estimate: f64) -> CoreError {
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
    pub(crate) fn new(n: usize, start: &EndConditions, end: &EndConditions) -> Result<Solver> {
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

    /// The formulation of the preferred (better-conditioned) factorisation.
    pub(crate) fn formulation(&self) -> Formulation {
        self.candidates[0].formulation
    }

    /// Optimal normalised Bernstein coefficients (length 2n) for fixed values `f` (one per
    /// fixed entry, start orders then end orders) and targets `t` (one per weighted entry,
    /// then the matrix targets of the start and the end in the order of their orders).
    /// Returns (coefficients, formulation used, error estimate). Fixed positions are
    /// reproduced exactly. A formulation whose a-posteriori error estimate (condition x
    /// cancellation in forming b) exceeds the limit is not used.
    pub(crate) fn solve(&self, f: &[f64], t: &[f64]) -> Result<Solution> {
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
    pub(super) fn penalty_at(&self, z: &[f64], t: &[f64]) -> f64 {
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
pub(crate) struct EndData {
    pub conditions: EndConditions,
    /// `values[i][d]`: the value (fixed) or target (weighted) of order i on axis d; ignored
    /// for natural entries (inline up to three axes).
    pub values: Vec<smallvec::SmallVec<[f64; 3]>>,
    /// Targets of the matrix weight, `matrix_targets[r][d]` for its r-th order.
    pub matrix_targets: Vec<Vec<f64>>,
}

/// A solved plan.
#[derive(Clone, Debug)]
pub(crate) struct Plan {
    pub trajectory: Trajectory,
    pub formulation: Formulation,
    pub condition: f64,
}

pub(super) fn normalize_end(end: &EndConditions, n: usize, duration: f64) -> EndConditions {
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

pub(super) fn check_values(side: Side, data: &EndData, n: usize, dims: usize) -> Result<()> {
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
pub(super) fn axis_data(_order: usize, duration: f64, ends: [&EndData; 2], d: usize, f: &mut Vec<f64>, t: &mut Vec<f64>) {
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
pub(super) fn lean_cache() -> &'static Mutex<HashMap<Vec<u8>, Option<Arc<Lean>>>> {
    static CACHE: std::sync::OnceLock<Mutex<HashMap<Vec<u8>, Option<Arc<Lean>>>>> = std::sync::OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

pub(super) fn kind_of(c: &Condition) -> Kind {
    match c {
        Condition::Fixed => Kind::Fixed,
        Condition::Natural => Kind::Natural,
        Condition::Weighted(_) => Kind::Weighted,
    }
}

/// Single plans without matrix weights: the cached control-form kernel of their structure
/// (the factorisation does not depend on the weights), used when its estimate is at most
/// [`GOOD_CONDITION`]; None sends the plan to the general two-formulation solver.
pub(super) fn plan_cached(n: usize, start_time: f64, duration: f64, start: &EndData, end: &EndData, dims: usize) -> Result<Option<Plan>> {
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
    let mut tri = vec![[0.0; 1]; size * size];
    let mut profiles: Vec<Arc<dyn NormalizedProfile>> = Vec::with_capacity(dims);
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
        profiles.push(Arc::new(Bernstein::new(out)));
        axes.push(Axis { profile: d, offset: 0.0, scale: 1.0 });
    }
    let trajectory = Trajectory::new(start_time, duration, profiles, axes, cost)?;
    Ok(Some(Plan { trajectory, formulation: Formulation::Control, condition }))
}

/// One 1-D plan without matrix weights from flat arrays (the fast entry of the Python
/// binding): `kinds[e * n + i]`, physical `weights` (read for weighted entries) and
/// `values` (value or target; ignored for natural entries), start orders then end orders.
pub(crate) fn plan_scalar(order: usize, start_time: f64, duration: f64, kinds: &[Kind], weights: &[f64], values: &[f64]) -> Result<Plan> {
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
            let mut tri = [[0.0; 1]; LEAN_SIZE * LEAN_SIZE];
            if let Some((cost, estimate)) = lean.solve(&input, 0, &mut out, &mut tri, GOOD_CONDITION) {
                let profile = Bernstein::new(out);
                let trajectory = Trajectory::new(start_time, duration, vec![Arc::new(profile)], vec![Axis { profile: 0, offset: 0.0, scale: 1.0 }], cost)?;
                return Ok(Plan { trajectory, formulation: Formulation::Control, condition: estimate });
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
        values: (0..n).map(|i| smallvec::smallvec![if kinds[e * n + i] == Kind::Natural { 0.0 } else { values[e * n + i] }]).collect(),
        matrix_targets: vec![],
    };
    plan(n, start_time, duration, &end_data(0), &end_data(1))
}

/// Plan the movement minimising criterion (26) with the given boundary conditions.
/// Values are physical (derivative i in unit/s^i); weights physical (docs/corrections.md, point 3).
pub(crate) fn plan(order: usize, start_time: f64, duration: f64, start: &EndData, end: &EndData) -> Result<Plan> {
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
        profiles.push(Arc::new(Bernstein::new(solution.coefficients)));
        axes.push(Axis { profile: d, offset: 0.0, scale: 1.0 });
    }
    let cost = normalized_cost * duration.powi(1 - 2 * n as i32);
    let trajectory = Trajectory::new(start_time, duration, profiles, axes, cost)?;
    Ok(Plan { trajectory, formulation, condition })
}

//! Uniqueness of the optimum (docs/boundary-conditions.md): decided exactly, in rational
//! arithmetic. The criterion is strictly convex iff no nonzero polynomial of degree < n
//! vanishes in every constrained order at both ends.

use super::*;

// ------------------------------------------------------------------------------ uniqueness

/// The constrained entries of one end for the uniqueness test: per-order mask and the matrix
/// weight (normalised).
pub(super) fn constrained(end: &EndConditions) -> Vec<bool> {
    end.conditions
        .iter()
        .map(|c| match c {
            Condition::Fixed => true,
            Condition::Natural => false,
            Condition::Weighted(w) => *w > 0.0,
        })
        .collect()
}

pub(super) fn falling_int(k: usize, i: usize) -> BigInt {
    let mut v = BigInt::one();
    for m in 0..i {
        v *= BigInt::from(k - m);
    }
    v
}

/// Row of the i-th derivative of the monomials s^k (k < n) at one end.
pub(super) fn derivative_row(side: Side, i: usize, n: usize) -> Vec<BigRational> {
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

pub(super) fn rational_rank(mut rows: Vec<Vec<BigRational>>, n: usize) -> usize {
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

pub(super) fn matrix_rows(side: Side, m: &MatrixWeight, n: usize) -> Vec<Vec<BigRational>> {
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
pub(super) fn is_unique(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]) -> bool {
    if matrices.iter().all(|m| m.is_none()) {
        if mask[0].iter().all(|b| *b) || mask[1].iter().all(|b| *b) {
            return true;
        }
        // Contiguous orders 0..k0 and 0..kT: unique iff k0 + kT + 2 >= n (docs/corrections.md, point 2).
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
pub(super) fn ill_posed_error(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]) -> CoreError {
    ill_posed_error_through(n, mask, matrices, &[])
}

/// [`ill_posed_error`] for a movement that also passes through fixed positions at the
/// interior normalised times `points` (via points).
fn ill_posed_error_through(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2], points: &[f64]) -> CoreError {
    let rank_of = |n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]| rank_through(n, mask, matrices, points);
    let mut masks = [mask[0].to_vec(), mask[1].to_vec()];
    let mut suggestions: Vec<(Side, usize)> = Vec::new();
    while rank_of(n, [&masks[0], &masks[1]], matrices) < n && suggestions.len() < 2 * n {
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
    let mut have = if fixed_words.is_empty() {
        "with no constrained boundary entry".to_string()
    } else {
        format!("with only {} constrained", fixed_words.join(", "))
    };
    if !points.is_empty() {
        have.push_str(&format!(" and {} via point(s)", points.len()));
    }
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

pub(super) fn rank_of(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2]) -> usize {
    rank_through(n, mask, matrices, &[])
}

/// The rank of the constrained rows, with a position row at every interior normalised time
/// of `points` (the monomials s^k, k < n, at that time; float times are exact rationals).
fn rank_through(n: usize, mask: [&[bool]; 2], matrices: [Option<&MatrixWeight>; 2], points: &[f64]) -> usize {
    let mut rows: Vec<Vec<BigRational>> = points
        .iter()
        .take(n)
        .map(|s| {
            let s = BigRational::from_float(*s).unwrap_or_else(BigRational::zero);
            let mut power = BigRational::one();
            (0..n)
                .map(|_| {
                    let value = power.clone();
                    power = &power * &s;
                    value
                })
                .collect()
        })
        .collect();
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


/// Uniqueness cache key: order and constrained masks (no matrix weights).
pub(super) type UniqueKey = (usize, Vec<bool>, Vec<bool>);

pub(super) fn unique_cache() -> &'static Mutex<HashMap<UniqueKey, bool>> {
    static CACHE: std::sync::OnceLock<Mutex<HashMap<UniqueKey, bool>>> = std::sync::OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

pub(super) fn bases_cache(n: usize) -> Arc<Bases> {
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
pub(crate) fn check_unique(n: usize, start: &EndConditions, end: &EndConditions) -> Result<()> {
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

/// Check uniqueness exactly for a movement that also passes through fixed positions at the
/// distinct interior normalised times `points` (via points): unique iff no nonzero polynomial
/// of degree < n vanishes at every point and in every constrained order at both ends (with n
/// or more points, always).
pub(crate) fn check_unique_through(n: usize, start: &EndConditions, end: &EndConditions, points: &[f64]) -> Result<()> {
    if points.len() >= n {
        return Ok(());
    }
    let masks = [constrained(start), constrained(end)];
    // An end that constrains all n derivatives leaves no polynomial of degree < n free.
    if masks.iter().any(|m| m.len() >= n && m[..n].iter().all(|c| *c)) {
        return Ok(());
    }
    let matrices = [start.matrix.as_ref(), end.matrix.as_ref()];
    if rank_through(n, [&masks[0], &masks[1]], matrices, points) == n {
        Ok(())
    } else {
        Err(ill_posed_error_through(n, [&masks[0], &masks[1]], matrices, points))
    }
}

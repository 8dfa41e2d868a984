//! The cached per-structure kernel (control form, small orders) shared by single plans and
//! batches: the weight-independent factorisation and a per-plan solve.

use super::*;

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

/// The allocation-free per-plan kernel of a batch group (its solve: [`Lean::solve_lanes`], in
/// lanes.rs): the same mathematics as [`BatchGroup::solve`], on stack arrays. The stacked rows
/// `sqrt(wbar_j) p_j` are folded into the QR factor of the effort rows by Givens rotations
/// (coefficients from nalgebra's `GivensRotation::cancel_y`), the standard QR row update.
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
}

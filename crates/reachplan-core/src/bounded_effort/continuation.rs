//! The arc structure by continuation in the duration: from a duration where the
//! large-duration structure (bang, singular, bang) meets the optimality conditions, the
//! duration shrinks towards the requested one; each step is a Newton solve from the previous
//! solution, and where the optimality conditions fail (an event) the structure changes:
//! - a duration crosses zero: the arc goes (equal neighbours merge);
//! - the singular control reaches the bound on a singular arc: a bang arc of that sign is
//!   inserted (at the arc's end, or splitting it);
//! - the switching function touches zero inside a bang arc: a singular arc is inserted there.
//!
//! Every event comes with its mirror image (the optimum is symmetric about T / 2:
//! u(T - t) = (-1)^(n+1) u(t)).

use super::arcs::{simulate, scales, power_coefficients, power_derivatives, violation, shift, ArcKind, Candidate, coefficient_count};
use super::exact::{rough_newton, three_arcs, OPTIMALITY};
use crate::numerics::inverse_factorials;

/// Most continuation steps before giving up.
const STEPS: usize = 3000;

/// Smallest relative step of the duration ratio before an event is applied.
const SMALLEST_STEP: f64 = 1e-7;

/// A failure of the optimality conditions at one place.
#[derive(Clone, Copy, Debug)]
enum Event {
    /// |r| above the bound on singular arc `arc` at fraction `at` of it, with this sign.
    Singular { arc: usize, at: f64, sign: f64 },
    /// psi of the wrong sign on bang arc `arc` at fraction `at` of it.
    Bang { arc: usize, at: f64 },
}

/// The solution for the normalised bound `bound(ratio_target)`, by continuation from a
/// larger ratio T / T_min, each step among the symmetric candidates when `symmetric`
/// ([`super::exact::rough_newton`]). None if the continuation fails.
pub(super) fn solve(order: usize, target: f64, bound: impl Fn(f64) -> f64, symmetric: bool) -> Option<Candidate> {
    let newton = |order: usize, bound: f64, candidate: Candidate| rough_newton(order, bound, candidate, symmetric);
    let valid = |c: &Candidate, b: f64| {
        c.unknowns[..c.kinds.len()].iter().all(|d| *d > 0.0) && violation(order, b, c) <= OPTIMALITY
    };
    let mut ratio = target;
    let mut current = None;
    for _ in 0..60 {
        if let Some(c) = newton(order, bound(ratio), three_arcs(order, bound(ratio))) {
            if valid(&c, bound(ratio)) {
                current = Some(c);
                break;
            }
        }
        ratio *= 1.25;
    }
    let mut current = current?;
    let mut step = 0.02;
    for _ in 0..STEPS {
        if ratio <= target {
            return Some(current);
        }
        let next_ratio = (ratio * (1.0 - step)).max(target);
        let b = bound(next_ratio);
        let attempt = newton(order, b, current.clone());
        if let Some(next) = attempt.as_ref().filter(|c| valid(c, b)) {
            current = next.clone();
            ratio = next_ratio;
            step = (step * 1.5).min(0.05);
            continue;
        }
        if step > SMALLEST_STEP {
            step /= 4.0;
            continue;
        }
        let next = attempt?;
        // At the event the new structure is degenerate (an arc of zero length): seed the
        // inserted arcs with a small length and solve a little beyond the event.
        let mut accepted = None;
        for fraction in [1e-4, 1e-3, 1e-2, 3e-2] {
            let changed = if next.unknowns[..next.kinds.len()].iter().any(|d| *d <= 0.0) {
                prune(&next)
            } else {
                let found = events(order, b, &next);
                if found.is_empty() {
                    return None;
                }
                insert(&next, &found, fraction)
            };
            let beyond = (next_ratio * (1.0 - fraction)).max(target);
            if let Some(solved) = newton(order, bound(beyond), changed).filter(|c| valid(c, bound(beyond))) {
                accepted = Some((solved, beyond));
                break;
            }
        }
        let (solved, beyond) = accepted?;
        current = solved;
        ratio = beyond;
        step = 1e-3;
    }
    None
}

/// The arcs of a candidate with every non-positive duration removed (its length given to
/// the previous arc) and equal neighbours merged.
fn prune(candidate: &Candidate) -> Candidate {
    let k = candidate.kinds.len();
    let rest = candidate.unknowns[k..].to_vec();
    let mut arcs: Vec<(ArcKind, f64)> = Vec::new();
    for (kind, d) in candidate.kinds.iter().zip(&candidate.unknowns[..k]) {
        if *d <= 0.0 {
            if let Some(last) = arcs.last_mut() {
                last.1 += d;
            }
            continue;
        }
        match arcs.last_mut() {
            Some(last) if last.0 == *kind => last.1 += d,
            _ => arcs.push((*kind, *d)),
        }
    }
    build(&arcs, rest)
}

fn build(arcs: &[(ArcKind, f64)], rest: Vec<f64>) -> Candidate {
    let mut unknowns: Vec<f64> = arcs.iter().map(|a| a.1).collect();
    unknowns.extend(rest);
    Candidate { kinds: arcs.iter().map(|a| a.0).collect(), unknowns }
}

/// The events of a candidate (the worst per arc) and their mirror images.
fn events(order: usize, bound: f64, candidate: &Candidate) -> Vec<Event> {
    let (arcs, _, _, _) = simulate(order, bound, candidate);
    let (_, psi_scale, _) = scales(order, &arcs);
    let count = coefficient_count(order);
    let powers = power_coefficients(&candidate.unknowns[arcs.len()..arcs.len() + count]);
    let f = inverse_factorials(order + count + 2);
    let mut found = Vec::new();
    for (j, arc) in arcs.iter().enumerate() {
        let mut worst = (OPTIMALITY, None);
        for i in 0..=256 {
            let at = i as f64 / 256.0;
            let h = arc.duration * at;
            match arc.kind {
                ArcKind::Singular => {
                    let r = if count > 0 { power_derivatives(&powers, arc.start + h)[0] } else { 0.0 };
                    let v = r.abs() / bound - 1.0;
                    if v > worst.0 {
                        worst = (v, Some(Event::Singular { arc: j, at, sign: r.signum() }));
                    }
                }
                kind => {
                    let v = kind.sign() * shift(&arc.switching, h, 1, &f)[0] / psi_scale;
                    if v > worst.0 {
                        worst = (v, Some(Event::Bang { arc: j, at }));
                    }
                }
            }
        }
        found.extend(worst.1);
    }
    let k = arcs.len();
    let mirror = if order % 2 == 1 { 1.0 } else { -1.0 };
    let mirrored: Vec<Event> = found
        .iter()
        .map(|e| match *e {
            Event::Singular { arc, at, sign } => Event::Singular { arc: k - 1 - arc, at: 1.0 - at, sign: mirror * sign },
            Event::Bang { arc, at } => Event::Bang { arc: k - 1 - arc, at: 1.0 - at },
        })
        .collect();
    for e in mirrored {
        let duplicate = found.iter().any(|f| match (f, &e) {
            (Event::Singular { arc: a, at: x, .. }, Event::Singular { arc: b, at: y, .. })
            | (Event::Bang { arc: a, at: x }, Event::Bang { arc: b, at: y }) => a == b && (x - y).abs() < 0.05,
            _ => false,
        });
        if !duplicate {
            found.push(e);
        }
    }
    found
}

/// The candidate with the arcs that the events call for inserted.
fn insert(candidate: &Candidate, events: &[Event], fraction: f64) -> Candidate {
    let k = candidate.kinds.len();
    let rest = candidate.unknowns[k..].to_vec();
    let mut arcs: Vec<(ArcKind, f64)> = Vec::new();
    let kind_of = |sign: f64| if sign > 0.0 { ArcKind::Upper } else { ArcKind::Lower };
    for j in 0..k {
        let (kind, d) = (candidate.kinds[j], candidate.unknowns[j]);
        let mine: Vec<&Event> = events
            .iter()
            .filter(|e| match e {
                Event::Singular { arc, .. } | Event::Bang { arc, .. } => *arc == j,
            })
            .collect();
        if mine.is_empty() {
            arcs.push((kind, d));
            continue;
        }
        // Points (fraction, inserted kind) inside this arc, sorted.
        let mut points: Vec<(f64, ArcKind)> = mine
            .iter()
            .map(|e| match **e {
                Event::Singular { at, sign, .. } => (at, kind_of(sign)),
                Event::Bang { at, .. } => (at, ArcKind::Singular),
            })
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let seed = fraction * d.max(1e-300);
        let mut done = 0.0;
        for (at, inserted) in points {
            let at = at.clamp(0.0, 1.0);
            let piece = (at - done) * d - if done > 0.0 { seed } else { 0.0 };
            if piece > 0.0 {
                arcs.push((kind, piece));
            }
            arcs.push((inserted, seed));
            done = at;
        }
        let tail = (1.0 - done) * d - seed;
        if tail > 0.0 {
            arcs.push((kind, tail));
        }
    }
    // Equal neighbours merge (an inserted arc next to one of its own kind).
    let mut merged: Vec<(ArcKind, f64)> = Vec::new();
    for (kind, d) in arcs {
        match merged.last_mut() {
            Some(last) if last.0 == kind => last.1 += d,
            _ => merged.push((kind, d)),
        }
    }
    build(&merged, rest)
}

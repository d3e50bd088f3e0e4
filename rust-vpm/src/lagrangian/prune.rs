//! Conservative pruning: the weak lattice nodes a remesh leaves are removed, their strength
//! handed to the kept nodes around them so that nothing the flow conserves is lost.
//!
//! Each M4′ remesh spreads the edge of a particle set by a lattice spacing (the kernel's
//! support is 4h), and the new outer ring carries strengths far below the core's. Keeping
//! every node grows the set at every remesh: 889 → 3,268 particles over 20,000 steps of a
//! vortex at rest (bench/results/2026-12-25-long-run.md) with a core that did not widen.
//! Dropping them outright bounds the count but loses their circulation and moves the
//! impulses. Here a node with |Γ| ≤ cut gives its Γ (and its enthalpy-dip strength q) to
//! the kept nodes of the (2R+1)² window around it with weights w_j that satisfy
//!
//!   Σ w_j = 1,   Σ w_j (x_j − x) = 0,   Σ w_j |x_j − x|² = 0,
//!
//! so the total circulation Σ Γ, the linear impulse Σ Γ (y, −x) and the angular impulse
//! Σ Γ |x|² (Cottet & Koumoutsakos 2000, §2.4, the invariants of 2D vortex methods) are
//! kept to round-off. Of the weights that do, it takes the smallest in the 2-norm,
//! w = Aᵀ (A Aᵀ)⁻¹ e₁ with A's rows (1, Δx, Δy, |Δx|²) over the window (in units of h):
//! the moment conditions are those M4′ itself satisfies (it reproduces quadratics), and the
//! minimum norm spreads the strength over the window rather than piling it on a few nodes.
//! At the edge of a set the weights must extrapolate (for three nodes in a row at 1, 2, 3 h
//! they are 3, −3, 1), so a pruned node adds at most a few times its own strength, itself
//! below the cut, to nodes above it. A node whose window holds too few kept nodes is given
//! to those of a wider window: a weak node that stayed because no window took it would be
//! spread to 16 weak nodes by the next remesh, and a cluster of them would grow without
//! end (a 1% cut did that, 1,085 -> 47,000 nodes in 60 remeshes, before the windows
//! widened). A set whose kept nodes cannot keep the moments at all (one to three of them,
//! or all on one line or circle) gives each weak node whole to the nearest kept node: the
//! circulation is kept, the impulses move by at most the node's |Γ| (below the cut) times
//! the distance.

use nalgebra::{Matrix4, Vector4};
use std::collections::BTreeMap;

/// A lattice node's strengths: (Γ (m²/s), q, the enthalpy-dip strength), keyed by (i, j).
pub type Nodes = BTreeMap<(i64, i64), (f64, f64)>;

/// The windows' half-widths (in lattice spacings) tried for a node in turn: the nearest
/// first, then wider until the kept set's far side (2^20 spacings, beyond any lattice a
/// remesh allows).
const WINDOWS: [i64; 11] = [2, 4, 8, 16, 32, 64, 256, 1024, 4096, 65536, 1 << 20];

/// What a pruning did: nodes removed (of which given whole to the nearest kept node, for
/// want of a window that keeps the moments), and weak nodes kept (there was no kept node).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Pruned {
    pub removed: usize,
    pub to_nearest: usize,
    pub kept_weak: usize,
}

/// Remove the nodes with |Γ| ≤ `cut`, their Γ and q given to kept nodes (module notes).
/// Deterministic: nodes are visited in lattice order and the kept set is fixed first.
pub fn prune(nodes: &mut Nodes, cut: f64) -> Pruned {
    let weak: Vec<(i64, i64)> = nodes.iter().filter(|(_, n)| n.0.abs() <= cut).map(|(k, _)| *k).collect();
    if weak.is_empty() {
        return Pruned::default();
    }
    let kept: Vec<(i64, i64)> = nodes.iter().filter(|(_, n)| n.0.abs() > cut).map(|(k, _)| *k).collect();
    let is_kept = |k: &(i64, i64)| nodes.get(k).is_some_and(|n| n.0.abs() > cut);
    let mut gifts: Vec<((i64, i64), f64, f64)> = Vec::new();
    let mut removed: Vec<(i64, i64)> = Vec::new();
    let mut pruned = Pruned::default();
    for &(i, j) in &weak {
        let (g, q) = nodes[&(i, j)];
        // The kept nodes within r of (i, j), as offsets in lattice order: from the window
        // while it is smaller than the kept set, from the kept set beyond.
        let within = |r: i64| -> Vec<(i64, i64)> {
            if (2 * r + 1) * (2 * r + 1) <= kept.len() as i64 {
                (-r..=r).flat_map(|a| (-r..=r).map(move |b| (a, b))).filter(|&(a, b)| is_kept(&(i + a, j + b))).collect()
            } else {
                kept.iter().map(|&(ki, kj)| (ki - i, kj - j)).filter(|&(a, b)| a.abs() <= r && b.abs() <= r).collect()
            }
        };
        let share = WINDOWS.iter().find_map(|&r| {
            let around = within(r);
            moment_weights(&around).map(|w| (around, w))
        });
        match share {
            Some((around, w)) => {
                for ((a, b), w) in around.iter().zip(w) {
                    gifts.push(((i + a, j + b), w * g, w * q));
                }
                removed.push((i, j));
                pruned.removed += 1;
            }
            // Too few kept nodes for the moments (a set of one to three nodes, or all in
            // a line): the nearest takes it all, circulation kept, the impulses moved by
            // at most |Γ| × the distance, |Γ| below the cut
            None => match kept.iter().min_by_key(|&&(ki, kj)| (ki - i).pow(2) + (kj - j).pow(2)) {
                Some(&k) => {
                    gifts.push((k, g, q));
                    removed.push((i, j));
                    pruned.removed += 1;
                    pruned.to_nearest += 1;
                }
                None => pruned.kept_weak += 1,
            },
        }
    }
    // Removed only now, so that every node's window saw the same kept set.
    for k in &removed {
        nodes.remove(k);
    }
    for (k, dg, dq) in gifts {
        let n = nodes.get_mut(&k).expect("gifts go to kept nodes");
        n.0 += dg;
        n.1 += dq;
    }
    pruned
}

/// The minimum-norm weights on nodes at offsets `around` (lattice spacings) that keep the
/// moments 1, Δx, Δy and |Δx|² (module notes), or None when the offsets cannot (fewer than
/// four, or all on one line or circle: A Aᵀ singular).
fn moment_weights(around: &[(i64, i64)]) -> Option<Vec<f64>> {
    if around.len() < 4 {
        return None;
    }
    let rows: Vec<Vector4<f64>> = around
        .iter()
        .map(|&(a, b)| {
            let (dx, dy) = (a as f64, b as f64);
            Vector4::new(1.0, dx, dy, dx * dx + dy * dy)
        })
        .collect();
    let gram: Matrix4<f64> = rows.iter().map(|r| r * r.transpose()).sum();
    // Singular (collinear or concyclic offsets) when the smallest pivot vanishes beside the
    // largest entry; the offsets are small integers, so the scale is fixed.
    let chol = gram.cholesky()?;
    let l = chol.l();
    let (lo, hi) = (0..4).fold((f64::INFINITY, 0.0f64), |(lo, hi), k| (lo.min(l[(k, k)]), hi.max(l[(k, k)])));
    if lo <= 1e-6 * hi {
        return None;
    }
    let y = chol.solve(&Vector4::new(1.0, 0.0, 0.0, 0.0));
    Some(rows.iter().map(|r| r.dot(&y)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lagrangian::remesh::Lattice;
    use crate::lagrangian::vortices::{lamb_oseen_vorticity, seed_vortices, Core, VortexConfig, VortexKind};
    use crate::lagrangian::vorticity::{relative_l2, vorticity_at};
    use crate::particles::Particles;
    use proptest::prelude::*;

    /// Σ Γ, Σ q, Σ Γ (i, j), Σ Γ (i² + j²) and Σ |Γ| of a node set (lattice units).
    fn moments(nodes: &Nodes) -> [f64; 6] {
        nodes.iter().fold([0.0; 6], |m, (&(i, j), &(g, q))| {
            let (x, y) = (i as f64, j as f64);
            [m[0] + g, m[1] + q, m[2] + g * x, m[3] + g * y, m[4] + g * (x * x + y * y), m[5] + g.abs()]
        })
    }

    fn lamb_oseen(rc: f64, h: f64) -> Particles {
        let v = VortexConfig { kind: VortexKind::LambOseen, x: 0.0, y: 0.0, gamma: 0.5, core_radius: Some(rc), radius: None, profile: None };
        seed_vortices(&[v], h, h, 0.0, Core::Exact).unwrap().particles
    }

    #[test]
    fn weights_keep_the_four_moments_and_extrapolate_at_an_edge() {
        let around = [(1, 0), (2, 0), (3, 0), (1, 1), (2, -1), (1, -2)];
        let w = moment_weights(&around).unwrap();
        let m = |f: &dyn Fn(f64, f64) -> f64| around.iter().zip(&w).map(|(&(a, b), w)| w * f(a as f64, b as f64)).sum::<f64>();
        assert!((m(&|_, _| 1.0) - 1.0).abs() < 1e-13);
        assert!(m(&|x, _| x).abs() < 1e-13 && m(&|_, y| y).abs() < 1e-13);
        assert!(m(&|x, y| x * x + y * y).abs() < 1e-12);
        // Three in a row (the module notes' 3, -3, 1) cannot keep Δy's moment apart from the
        // others: collinear offsets are refused.
        assert!(moment_weights(&[(1, 0), (2, 0), (3, 0), (4, 0)]).is_none());
        assert!(moment_weights(&[(1, 0), (0, 1), (-1, 0)]).is_none());
    }

    /// A remeshed Lamb–Oseen core (r_c = 5 h) pruned at 1e-4 of its largest strength: half the
    /// nodes (664 of 1,316), the invariants to round-off, and the vorticity as close to the
    /// exact as the unpruned set's (relative L2 0.00068 against 0.00067 over ±3 r_c).
    #[test]
    fn pruning_a_core_keeps_its_invariants_and_its_field() {
        let (rc, h) = (0.1, 0.02);
        let p = lamb_oseen(rc, h);
        let lat = |drop_below| Lattice { origin: (0.003, -0.007), h, sigma: h, drop_below };
        let (full, pruned) = (lat(0.0).remesh(&p).unwrap(), lat(1e-4).remesh(&p).unwrap());
        assert!(pruned.len() * 2 < full.len() + 50, "{} of {} nodes kept", pruned.len(), full.len());
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(rel(pruned.total_circulation(), p.total_circulation()) < 1e-13);
        let (a, b) = (pruned.linear_impulse(), p.linear_impulse());
        assert!((a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15, "{a:?} {b:?}");
        assert!(rel(pruned.angular_impulse(), p.angular_impulse()) < 1e-12);
        let probes: Vec<(f64, f64)> = (-20..=20).flat_map(|i| (-20..=20).map(move |j| (i as f64 * 0.015, j as f64 * 0.015))).collect();
        let (tx, ty): (Vec<f64>, Vec<f64>) = probes.iter().copied().unzip();
        let exact: Vec<f64> = probes.iter().map(|(x, y)| lamb_oseen_vorticity(0.5, rc * rc, x * x + y * y)).collect();
        let (e_full, e_pruned) = (
            relative_l2(&vorticity_at(&full, &tx, &ty, 1e-10).unwrap(), &exact).unwrap(),
            relative_l2(&vorticity_at(&pruned, &tx, &ty, 1e-10).unwrap(), &exact).unwrap(),
        );
        // (1e-5: 834 nodes, L2 0.00067; 1e-3: 498, 0.00102; 1e-2: 334, 0.00954)
        assert!(e_pruned < e_full + 1e-4, "L2 pruned {e_pruned:.5} against unpruned {e_full:.5}");
    }

    /// The long run's drift (module notes) in miniature: a core turned a little and remeshed
    /// 60 times grows by a ring each time unless pruned; pruned, its count stays bounded.
    #[test]
    fn pruning_bounds_the_count_of_a_core_remeshed_again_and_again() {
        let h = 0.02;
        let run = |drop_below: f64| {
            let lat = Lattice { origin: (0.0, 0.0), h, sigma: h, drop_below };
            let mut p = lamb_oseen(0.1, h);
            let mut counts = Vec::new();
            for _ in 0..60 {
                // A solid-body turn of 0.3 rad moves every node off the lattice.
                let (c, s) = (0.3f64.cos(), 0.3f64.sin());
                for k in 0..p.len() {
                    let (x, y) = (p.x[k], p.y[k]);
                    (p.x[k], p.y[k]) = (c * x - s * y, s * x + c * y);
                }
                p = lat.remesh(&p).unwrap();
                counts.push(p.len());
            }
            counts
        };
        let (kept, pruned) = (run(1e-12), run(1e-4));
        assert!(kept[59] > kept[19] + kept[19] / 4, "unpruned counts {} -> {}", kept[19], kept[59]);
        assert!(pruned[59] <= pruned[19] + pruned[19] / 50, "pruned counts {} -> {}", pruned[19], pruned[59]);
    }

    /// Four kept nodes on one circle cannot keep the angular impulse of a node outside it:
    /// the nearest takes its circulation.
    #[test]
    fn a_weak_node_the_kept_nodes_cannot_take_goes_to_the_nearest() {
        let square = [((0, 0), (1.0, 0.0)), ((1, 0), (1.0, 0.0)), ((0, 1), (1.0, 0.0)), ((1, 1), (1.0, 0.0))];
        let mut nodes: Nodes = square.into_iter().chain([((40, 41), (1e-9, 2e-9))]).collect();
        let pruned = prune(&mut nodes, 1e-6);
        assert_eq!(pruned, Pruned { removed: 1, to_nearest: 1, kept_weak: 0 });
        assert_eq!(nodes.len(), 4);
        assert_eq!(nodes[&(1, 1)], (1.0 + 1e-9, 2e-9));
        assert!((moments(&nodes)[0] - (4.0 + 1e-9)).abs() < 1e-15);
    }

    proptest! {
        /// Any node set, any cut: Σ Γ and Σ q are kept to round-off of Σ |Γ|, and so are
        /// the impulses unless the kept set was too small to keep them.
        #[test]
        fn pruning_keeps_the_invariants_of_any_node_set(
            raw in prop::collection::vec((-6i64..6, -6i64..6, -1.0f64..1.0, -1.0f64..1.0), 1..120),
            cut in 0.0f64..0.8,
        ) {
            let mut nodes: Nodes = raw.iter().map(|&(i, j, g, q)| ((i, j), (g, q))).collect();
            let before = moments(&nodes);
            let n = nodes.len();
            let pruned = prune(&mut nodes, cut);
            let after = moments(&nodes);
            prop_assert_eq!(nodes.len() + pruned.removed, n);
            // Round-off of Σ |Γ| times the moment's weight |x|^k (the nodes lie within
            // |x| ≤ 6√2 of the origin: a moment of Γ|x|² rounds at 72× that of Γ)
            let unit = before[5] * 100.0 * f64::EPSILON * 1e3;
            let r_max = 6.0 * std::f64::consts::SQRT_2;
            let scale = [unit, unit, unit * r_max, unit * r_max, unit * r_max * r_max];
            // The impulses (moments 2-4) whenever no node went whole to the nearest
            let kept_moments = if pruned.to_nearest == 0 { 5 } else { 2 };
            for k in 0..kept_moments {
                prop_assert!((after[k] - before[k]).abs() <= scale[k], "moment {}: {} -> {}", k, before[k], after[k]);
            }
        }
    }
}

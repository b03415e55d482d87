//! The decision-variable layout of the multiple-shooting transcription.
//!
//! The vector is `[T_0 .. T_{P-1}, node(0,0), node(0,1), ..., node(P-1, N-1)]` where each
//! node is `[x (2 nq), s (nu)]`: the state at the start of a segment and the scaled
//! controls there. Controls are piecewise linear and continuous, so a segment's end
//! control is the next node's control (the last node wraps to the first: one stride is
//! periodic). For the amputee default (P = 8, N = 6, nq = 9, nu = 14) this is
//! `8 + 8 * 6 * 32 = 1544` unknowns. Parameters that belong to no node (the impedance
//! law's, [`crate::impedance`]) follow at the end, so the node indices do not depend on
//! them.

use std::ops::Range;

/// Index helpers over the decision vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Number of contact phases.
    pub phases: usize,
    /// Segments per phase.
    pub segments: usize,
    /// State size (2 nq).
    pub nx: usize,
    /// Control size (muscles + actuators).
    pub nu: usize,
    /// Parameters after the nodes (0 for every prosthesis but the impedance one).
    pub params: usize,
}

/// A shooting node: phase and segment within it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Node {
    /// Phase index.
    pub phase: usize,
    /// Segment index within the phase.
    pub seg: usize,
}

impl Layout {
    /// Total number of unknowns.
    pub fn len(&self) -> usize {
        self.params_start() + self.params
    }

    /// Index of the first parameter after the nodes.
    pub fn params_start(&self) -> usize {
        self.phases + self.nodes() * (self.nx + self.nu)
    }

    /// Index of parameter `k` after the nodes.
    pub fn param(&self, k: usize) -> usize {
        debug_assert!(k < self.params);
        self.params_start() + k
    }

    /// Always false: a layout has at least its durations.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of shooting nodes (= segments in the stride).
    pub fn nodes(&self) -> usize {
        self.phases * self.segments
    }

    /// Index of the duration of `phase`.
    pub fn duration(&self, phase: usize) -> usize {
        debug_assert!(phase < self.phases);
        phase
    }

    fn base(&self, node: Node) -> usize {
        debug_assert!(node.phase < self.phases && node.seg < self.segments);
        self.phases + (node.phase * self.segments + node.seg) * (self.nx + self.nu)
    }

    /// Indices of the state at `node`.
    pub fn state(&self, node: Node) -> Range<usize> {
        let b = self.base(node);
        b..b + self.nx
    }

    /// Indices of the scaled controls at `node`.
    pub fn controls(&self, node: Node) -> Range<usize> {
        let b = self.base(node) + self.nx;
        b..b + self.nu
    }

    /// The node after `node` in the stride, wrapping from the last to the first.
    pub fn next(&self, node: Node) -> Node {
        if node.seg + 1 < self.segments {
            Node {
                phase: node.phase,
                seg: node.seg + 1,
            }
        } else {
            Node {
                phase: (node.phase + 1) % self.phases,
                seg: 0,
            }
        }
    }

    /// All nodes in stride order.
    pub fn all_nodes(&self) -> impl Iterator<Item = Node> + '_ {
        (0..self.phases)
            .flat_map(move |phase| (0..self.segments).map(move |seg| Node { phase, seg }))
    }

    /// Position of `node` in stride order.
    pub fn ordinal(&self, node: Node) -> usize {
        node.phase * self.segments + node.seg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_amputee_problem_has_1544_unknowns() {
        let l = Layout {
            phases: 8,
            segments: 6,
            nx: 18,
            nu: 14,
            params: 0,
        };
        assert_eq!(l.len(), 1544);
    }

    #[test]
    fn blocks_tile_the_vector_without_overlap() {
        let l = Layout {
            phases: 3,
            segments: 2,
            nx: 4,
            nu: 2,
            params: 0,
        };
        let mut seen = vec![false; l.len()];
        for p in 0..l.phases {
            seen[l.duration(p)] = true;
        }
        for n in l.all_nodes() {
            for i in l.state(n).chain(l.controls(n)) {
                assert!(!seen[i], "index {i} used twice");
                seen[i] = true;
            }
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn next_wraps_to_the_first_node() {
        let l = Layout {
            phases: 2,
            segments: 2,
            nx: 1,
            nu: 1,
            params: 0,
        };
        assert_eq!(l.next(Node { phase: 0, seg: 1 }), Node { phase: 1, seg: 0 });
        assert_eq!(l.next(Node { phase: 1, seg: 1 }), Node { phase: 0, seg: 0 });
    }
}

//! A search tree of DIMT-RRT: nodes are states, each node (but the root) holds the
//! steering piece that links it to its parent, in the direction time runs.

use super::JointSpaceState;
use crate::planning::steering::DimtTrajectory;
use crate::planning::validity::JointLimits;

/// Which way edges run relative to the root.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Direction {
    /// Rooted at the start: a node's edge runs parent -> node.
    Forward,
    /// Rooted at the goal: a node's edge runs node -> parent.
    Backward,
}

struct Node {
    state: JointSpaceState,
    parent: Option<usize>,
    edge: Option<DimtTrajectory>,
}

pub(super) struct Tree {
    direction: Direction,
    nodes: Vec<Node>,
}

impl Tree {
    pub fn new(root: JointSpaceState, direction: Direction) -> Self {
        Self {
            direction,
            nodes: vec![Node {
                state: root,
                parent: None,
                edge: None,
            }],
        }
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn root(&self) -> &JointSpaceState {
        &self.nodes[0].state
    }

    pub fn state(&self, id: usize) -> &JointSpaceState {
        &self.nodes[id].state
    }

    /// The node closest to `target` by steering time in this tree's direction, with
    /// that time; None if no node can be steered (never for valid states).
    pub fn nearest(&self, target: &JointSpaceState, limits: &JointLimits) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (id, node) in self.nodes.iter().enumerate() {
            let (from, to) = self.orient(&node.state, target);
            let t = limits.steer_time(&from.q, &from.v, &to.q, &to.v);
            if t.is_finite() && best.is_none_or(|(_, b)| t < b) {
                best = Some((id, t));
            }
        }
        best
    }

    fn orient<'s>(
        &self,
        node: &'s JointSpaceState,
        other: &'s JointSpaceState,
    ) -> (&'s JointSpaceState, &'s JointSpaceState) {
        match self.direction {
            Direction::Forward => (node, other),
            Direction::Backward => (other, node),
        }
    }

    /// The (from, to) states of an edge between node `id` and `other`.
    pub fn edge_ends<'s>(
        &'s self,
        id: usize,
        other: &'s JointSpaceState,
    ) -> (&'s JointSpaceState, &'s JointSpaceState) {
        self.orient(&self.nodes[id].state, other)
    }

    fn push(&mut self, state: JointSpaceState, parent: usize, edge: DimtTrajectory) -> usize {
        self.nodes.push(Node {
            state,
            parent: Some(parent),
            edge: Some(edge),
        });
        self.nodes.len() - 1
    }

    /// Adds `target` under node `near` through `edge` (oriented in time), with
    /// `intermediate` states along the edge as nodes of their own; returns the id of
    /// the node holding `target`.
    pub fn attach(
        &mut self,
        near: usize,
        target: JointSpaceState,
        edge: DimtTrajectory,
        intermediate: usize,
    ) -> usize {
        let duration = edge.duration_s();
        let k = if duration > 0.0 { intermediate } else { 0 };
        let cuts: Vec<f64> = (0..=k + 1)
            .map(|i| duration * i as f64 / (k + 1) as f64)
            .collect();
        let cut_state = |i: usize| {
            let (q, v) = edge.state_at(cuts[i]);
            JointSpaceState { q, v }
        };
        let piece = |i: usize| edge.slice(cuts[i], cuts[i + 1]);
        match self.direction {
            Direction::Forward => {
                // near -> m1 -> ... -> mk -> target
                let mut parent = near;
                for i in 1..=k {
                    parent = self.push(cut_state(i), parent, piece(i - 1));
                }
                self.push(target, parent, piece(k))
            }
            Direction::Backward => {
                // target -> m1 -> ... -> mk -> near: add from near's side.
                let mut parent = near;
                for i in (1..=k).rev() {
                    parent = self.push(cut_state(i), parent, piece(i));
                }
                self.push(target, parent, piece(0))
            }
        }
    }

    fn edges_towards_root(&self, id: usize) -> Vec<DimtTrajectory> {
        let mut out = Vec::new();
        let mut at = id;
        while let (Some(parent), Some(edge)) = (self.nodes[at].parent, &self.nodes[at].edge) {
            out.push(edge.clone());
            at = parent;
        }
        out
    }

    /// Forward tree: the pieces from the root to node `id`, in time order.
    pub fn edges_from_root(&self, id: usize) -> Vec<DimtTrajectory> {
        debug_assert_eq!(self.direction, Direction::Forward);
        let mut edges = self.edges_towards_root(id);
        edges.reverse();
        edges
    }

    /// Backward tree: the pieces from node `id` to the root, in time order.
    pub fn edges_to_root(&self, id: usize) -> Vec<DimtTrajectory> {
        debug_assert_eq!(self.direction, Direction::Backward);
        self.edges_towards_root(id)
    }
}

//! A small symbolic engine: a hash-consed expression DAG over joint variables,
//! runtime parameters and constants, with simplification on construction,
//! differentiation, and a numeric interpreter. It knows nothing of syn.
//!
//! Invariant: a node's children always have smaller [`Id`]s than the node, so
//! the arena is a topological order and every pass is a forward loop.

mod diff;
mod eval;
mod graph;

pub use eval::Real;
pub use graph::{Graph, Id, Node, VELOCITY, children};

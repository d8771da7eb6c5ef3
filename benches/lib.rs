//! The benchmarks live in this package's bench targets; run them from the workspace root,
//! for example `cargo bench -p nullspace-benches --bench kinematics` (docs/performance.md).
//! They have a package of their own so that the README's `cargo test` compiles neither
//! criterion nor the peers' loaders.

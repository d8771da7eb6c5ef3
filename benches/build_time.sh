#!/usr/bin/env bash
# Wall time of building a crate that derives an arm: clean and incremental release
# builds of a crate deriving the paper's arm and an n = 12 pose arm, against the same
# crate without the derive and one that builds the nalgebra types an impl returns. Run from the workspace root: benches/build_time.sh
set -euo pipefail
root=$(pwd)
work=$root/target/build-time
rm -rf "$work"; mkdir -p "$work"
make_crate() { # name, body
  mkdir -p "$work/$1/src"
  cat > "$work/$1/Cargo.toml" <<TOML
[package]
name = "$1"
version = "0.0.0"
edition = "2024"
[dependencies]
nullspace = { path = "$root" }
[workspace]
TOML
  printf '%s\n' "$2" > "$work/$1/src/lib.rs"
}
paper='use nullspace::PlanarArm;
#[derive(PlanarArm)]
#[joints(revolute { a: 3.0 }, revolute { a: 2.5 }, revolute { a: 2.0 })]
pub struct Paper;'
joints=$(for k in $(seq 12); do printf 'revolute { a: 1.0 }, '; done)
big="use nullspace::PlanarArm;
#[derive(PlanarArm)]
#[arm(task = pose)]
#[joints($joints)]
pub struct Big;"
# the same nalgebra types an arm's impl returns, built without the derive: what
# instantiating them costs on its own
types='use nullspace::{Evaluation, MapCell, SMatrix, SVector};
pub fn types(q: &SVector<f64, 3>) -> (Evaluation<3, 2, 1>, MapCell<3, 2, 1>) {
    let m = SMatrix::<f64, 2, 3>::from_row_slice(&[q[0], q[1], q[2], q[0], q[1], q[2]]);
    let h = SMatrix::<f64, 3, 3>::from_row_slice(&[q[0]; 9]);
    let e = Evaluation { position: SVector::from_column_slice(&[q[0], q[1]]), jacobian: m, task_hessians: [h, h], det_jjt: q[0], manipulability: q[1], manipulability_gradient: *q, manipulability_hessian: h, null_basis: SMatrix::<f64, 3, 1>::from_column_slice(&[q[0], q[1], q[2]]) };
    let c = MapCell { position: e.position, jacobian: m, det_jjt: q[0], optimality_constraint: SVector::from_column_slice(&[q[2]]), adjugate_reduced_hessian: SMatrix::<f64, 1, 1>::from_row_slice(&[q[1]]) };
    (e, c)
}'
make_crate without 'pub use nullspace::DhArm;'
make_crate types "$types"
make_crate paper "$paper"
make_crate big "$big"
export CARGO_TARGET_DIR=$work/target
cargo build --release --quiet --manifest-path "$work/without/Cargo.toml" # dependencies, once
# resolving a new crate's dependencies (writing its Cargo.lock) takes ~1 s by itself and
# was once mistaken for compile time: resolve first, and time it apart
for c in types paper big; do
  s=$(date +%s.%N); cargo generate-lockfile --quiet --manifest-path "$work/$c/Cargo.toml"; e=$(date +%s.%N)
  echo "$c: resolving dependencies $(echo "$e - $s" | bc) s"
done
for c in without types paper big; do
  touch "$work/$c/src/lib.rs"
  s=$(date +%s.%N); cargo build --release --quiet --manifest-path "$work/$c/Cargo.toml"; e=$(date +%s.%N)
  echo "$c: $(echo "$e - $s" | bc) s (first build of the crate, dependencies built)"
done
echo "again (touch, rebuild the crate):"
for c in without types paper big; do
  touch "$work/$c/src/lib.rs"
  s=$(date +%s.%N); cargo build --release --quiet --manifest-path "$work/$c/Cargo.toml"; e=$(date +%s.%N)
  echo "$c: $(echo "$e - $s" | bc) s"
done

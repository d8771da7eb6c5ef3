#!/usr/bin/env bash
# Wall time of building a crate that derives an arm: clean and incremental release
# builds of a crate deriving the paper's arm and an n = 12 pose arm, against the same
# crate without the derive. Run from the workspace root: benches/build_time.sh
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
paper='#![allow(clippy::duplicated_attributes)]
use nullspace::PlanarArm;
#[derive(PlanarArm)]
#[dh(revolute, a = 3.0)]
#[dh(revolute, a = 2.5)]
#[dh(revolute, a = 2.0)]
pub struct Paper;'
big="#![allow(clippy::duplicated_attributes)]
use nullspace::PlanarArm;
#[derive(PlanarArm)]
#[arm(task = pose)]
$(for _ in $(seq 12); do echo '#[dh(revolute, a = 1.0)]'; done)
pub struct Big;"
make_crate without 'pub use nullspace::DhArm;'
make_crate paper "$paper"
make_crate big "$big"
export CARGO_TARGET_DIR=$work/target
cargo build --release --quiet --manifest-path "$work/without/Cargo.toml" # dependencies, once
for c in without paper big; do
  touch "$work/$c/src/lib.rs"
  s=$(date +%s.%N); cargo build --release --quiet --manifest-path "$work/$c/Cargo.toml"; e=$(date +%s.%N)
  echo "$c: $(echo "$e - $s" | bc) s (crate only, dependencies built)"
done
echo "again (touch, rebuild the crate):"
for c in without paper big; do
  touch "$work/$c/src/lib.rs"
  s=$(date +%s.%N); cargo build --release --quiet --manifest-path "$work/$c/Cargo.toml"; e=$(date +%s.%N)
  echo "$c: $(echo "$e - $s" | bc) s"
done

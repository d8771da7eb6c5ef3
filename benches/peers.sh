#!/bin/sh
# The benchmark peers, in a virtual environment of their own (target/peers): CasADi, which
# generates its C for the bundle into target/casadi, and Pinocchio with Eigen's headers,
# whose shim the kinematics bench compiles. Then: cargo bench -p nullspace-benches --bench kinematics
set -eu
cd "$(dirname "$0")/.."
python3 -m venv target/peers
target/peers/bin/pip install -q 'casadi>=3.8,<4' 'pin>=4,<5' cmeel-eigen
target/peers/bin/python benches/casadi_peer.py

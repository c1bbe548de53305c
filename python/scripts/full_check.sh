#!/usr/bin/env bash
# The Python tests with everything they can use, Stable-Baselines3 and PyTorch included
# (about 2 GB of wheels, which CI does not install: there the SB3 and PyTorch tests skip).
# Run from anywhere; the virtual environment is kept in target/full-venv for the next run.
set -euo pipefail
cd "$(dirname "$0")/../.."
venv=target/full-venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --disable-pip-version-check maturin numpy gymnasium pytest "ray[tune]" stable-baselines3
cargo build --quiet -p rlpath   # the parity test with `rlpath eval` uses the binary
VIRTUAL_ENV="$PWD/$venv" "$venv/bin/maturin" develop --quiet --release --manifest-path python/Cargo.toml
"$venv/bin/python" -m pytest -q -p no:cacheprovider -rs python/tests

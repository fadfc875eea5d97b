#!/usr/bin/env bash
# Builds the Python package (python/) into a fresh venv and runs its tests: pip installs maturin
# and pytest from PyPI, `maturin develop` builds the extension in the dev profile (sharing the
# target folder `cargo test` just used), then pytest runs python/tests on the shipped maps. First, the
# geometry of bench/points.py (the point-goal scorer's targets) on made-up polygons: standard library
# only, well under a second.
#
#   bash scripts/python-test.sh        # from anywhere; the venv is .venv in the checkout
set -euo pipefail
cd "$(dirname "$0")/.."
python3 bench/points.py --self-test
python3 -m venv .venv
. .venv/bin/activate
pip install --quiet maturin pytest
maturin develop -m python/Cargo.toml
pytest python/tests

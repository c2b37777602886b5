#!/usr/bin/env bash
# The Python package: `pip install ./python` in a fresh venv, clippy and fmt on its crate (a
# workspace of its own, outside the root's --workspace), then its pytest suite. Needs
# target/release/runner (built by `cargo test --workspace --release`) and PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$SECONDS
venv=$(mktemp -d)/venv
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
"$venv/bin/pip" install --quiet ./python pandas pytest matplotlib
echo "python: pip install ./python (+ pandas, pytest, matplotlib) took $((SECONDS - start)) s"
(cd python && cargo fmt --check && PYO3_PYTHON="$venv/bin/python" cargo clippy --all-targets -- -D warnings)
cd python/tests
KNOTFLOW_RUNNER="${KNOTFLOW_RUNNER:-$PWD/../../target/release/runner}" "$venv/bin/python" -m pytest -q -p no:cacheprovider .
echo "python: package step took $((SECONDS - start)) s"

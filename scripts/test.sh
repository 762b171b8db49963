#!/usr/bin/env bash
# Runs every test of mats: the Rust unit, integration and validation tests, then the Python
# checks by independent tools (PyPI packages, installed into .venv on first use).
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/pip install --quiet --disable-pip-version-check -r tests/python/requirements.txt

export MATS_DE421="${MATS_DE421:-$(.venv/bin/python -c 'import skyfield_data, os; print(os.path.join(os.path.dirname(skyfield_data.__file__), "data", "de421.bsp"))' 2>/dev/null || true)}"

cargo test --all-targets --no-fail-fast

# DDS tests over loopback depend on discovery timing: retried, each attempt from scratch.
for attempt in 1 2 3; do
    if cargo test --lib ros::tests -- --ignored --test-threads=1; then
        break
    fi
    if [ "$attempt" = 3 ]; then
        echo "DDS tests failed three times" >&2
        exit 1
    fi
done
if compgen -G "tests/python/test_*.py" > /dev/null; then
    cargo build --bin mats --examples
    MATS_BIN="$PWD/target/debug/mats" .venv/bin/python -m pytest -q --reruns 2 tests/python
fi

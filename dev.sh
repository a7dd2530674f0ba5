#!/usr/bin/env bash
# Sets up everything railwatt needs (a virtual environment, the Python dependencies, the Rust
# extension) and then runs the default scenario (demo) or the whole test suite (test). Safe to run
# again: steps already done are quick.
set -euo pipefail
cd "$(dirname "$0")"

VENV=${RAILWATT_VENV:-.venv}
PY=${PYTHON:-python3}

need() { command -v "$1" >/dev/null 2>&1 || { echo "dev.sh: '$1' is required but not installed" >&2; exit 1; }; }

setup() {
  need "$PY"
  need cargo
  if [ ! -x "$VENV/bin/python" ]; then
    echo "dev.sh: creating the virtual environment $VENV" >&2
    "$PY" -m venv "$VENV"
  fi
  "$VENV/bin/python" -m pip install --quiet --upgrade pip
  "$VENV/bin/python" -m pip install --quiet -r requirements-dev.txt
  echo "dev.sh: building the Rust extension ($1)" >&2
  if [ "$1" = release ]; then
    VIRTUAL_ENV="$PWD/$VENV" "$VENV/bin/maturin" develop --release --quiet
  else
    VIRTUAL_ENV="$PWD/$VENV" "$VENV/bin/maturin" develop --quiet
  fi
}

case "${1:-}" in
  demo)
    shift
    setup release
    "$VENV/bin/railwatt" run "$@"
    ;;
  test)
    setup debug
    # the HTML report is tested in a real headless browser (Debian's Chromium)
    if ! command -v chromium >/dev/null 2>&1 && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
      echo "dev.sh: installing chromium for the browser test" >&2
      apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
    fi
    echo "dev.sh: Rust tests" >&2
    # all targets: the criterion benchmarks run once each as tests, so they keep compiling and working
    cargo test -p railwatt-core --all-targets
    echo "dev.sh: Python tests" >&2
    "$VENV/bin/python" -m pytest -q
    ;;
  lint)
    setup debug
    # the tree's habits: formatting, lints and types (the same tools as in CI)
    for tool in rustfmt clippy; do
      if ! cargo "${tool/rustfmt/fmt}" --version >/dev/null 2>&1; then
        echo "dev.sh: installing the Rust component $tool" >&2
        rustup component add "$tool"
      fi
    done
    echo "dev.sh: rustfmt, clippy" >&2
    cargo fmt --all --check
    cargo clippy --workspace --all-targets -- -D warnings
    echo "dev.sh: ruff, mypy, stubtest" >&2
    "$VENV/bin/ruff" check python tests benchmarks scripts
    "$VENV/bin/ruff" format --check python tests benchmarks scripts
    "$VENV/bin/mypy"
    "$VENV/bin/python" -m mypy.stubtest railwatt._core
    ;;
  bench)
    setup release
    cargo bench -p railwatt-core --bench chain --bench planner --bench variant
    "$VENV/bin/python" benchmarks/bench_simulate.py
    "$VENV/bin/python" benchmarks/bench_sweep.py
    "$VENV/bin/python" benchmarks/bench_long_profile.py
    ;;
  *)
    echo "usage: ./dev.sh demo [run options] | test | lint | bench" >&2
    exit 2
    ;;
esac

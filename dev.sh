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
    "$VENV/bin/ruff" check python tests benchmarks scripts docs examples
    "$VENV/bin/ruff" format --check python tests benchmarks scripts docs examples
    "$VENV/bin/mypy"
    "$VENV/bin/python" -m mypy.stubtest railwatt._core
    ;;
  docs)
    # the documentation site, warnings as errors: its reference pages are generated from the
    # schemas and the option catalogue (docs/hooks.py), so the package must be built first
    setup debug
    "$VENV/bin/python" -m pip install --quiet -r requirements-docs.txt
    NO_MKDOCS_2_WARNING=1 "$VENV/bin/mkdocs" build --strict --site-dir "${SITE_DIR:-site}"
    ;;
  bench)
    setup release
    cargo bench -p railwatt-core --bench chain --bench planner --bench variant --bench optimal_family
    "$VENV/bin/python" benchmarks/bench_simulate.py
    "$VENV/bin/python" benchmarks/bench_sweep.py
    "$VENV/bin/python" benchmarks/bench_long_profile.py
    "$VENV/bin/python" benchmarks/bench_reports.py
    ;;
  wheel)
    # the abi3 wheel, installed into a fresh environment with no Rust on PATH: the core install
    # (no extras) runs the default scenario and writes its files; its size is printed
    setup release
    rm -rf dist
    "$VENV/bin/maturin" build --release --quiet --out dist
    WHEEL=$(ls dist/railwatt-*.whl)
    W=$(mktemp -d)
    "$PY" -m venv "$W/venv"
    "$W/venv/bin/python" -m pip install --quiet --upgrade pip
    "$W/venv/bin/python" -m pip install --quiet "$WHEEL"
    echo "dev.sh: core install from $WHEEL: $(du -sm "$W"/venv/lib/python*/site-packages | cut -f1) MB of site-packages" >&2
    du -sm "$W"/venv/lib/python*/site-packages/* | sort -rn | head -6 >&2
    (
      cd "$W"
      env -u CARGO_HOME -u RUSTUP_HOME PATH="$W/venv/bin:/usr/bin:/bin" sh -c '
        set -e
        if command -v cargo >/dev/null; then echo "dev.sh: cargo is on PATH" >&2; exit 1; fi
        railwatt run --out out > run.txt
        test -s out/results.xlsx && test -s out/summary.json && test -s out/timeseries.csv
        python -c "import railwatt, json; s = railwatt.run().simulation.summary; assert s[\"energy_balance_residual\"] < 1e-9; print(\"wheel smoke test: %.2f kWh net\" % s[\"energy_pantograph_net_kwh\"])"
        railwatt run --out html --format html 2> err.txt && exit 1
        grep -q "railwatt\[report\]" err.txt
      '
    )
    rm -rf "$W"
    ;;
  *)
    echo "usage: ./dev.sh demo [run options] | test | lint | docs | bench | wheel" >&2
    exit 2
    ;;
esac

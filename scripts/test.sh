#!/usr/bin/env bash
# The README's test command: installs what the tests need, builds the FMUs and runs every test,
# Rust and Python. Works on a fresh machine with only a Rust toolchain and python3.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

# fmi-sys generates its bindings with bindgen, which needs libclang.
if ! ldconfig -p 2>/dev/null | grep -q 'libclang\(-[0-9.]*\)\?\.so'; then
    step "installing libclang (needed by bindgen in fmi-sys)"
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libclang-dev >/dev/null
    else
        echo "libclang is missing: install libclang-dev (Debian/Ubuntu) or set LIBCLANG_PATH" >&2
        exit 1
    fi
fi

# The plots' text is rendered with a TrueType font (DejaVu Sans).
if [ ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] && [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    step "installing fonts-dejavu-core (plot labels)"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq fonts-dejavu-core >/dev/null
fi

step "Python venv with fmpy and pytest (.venv)"
if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --disable-pip-version-check -r tests/python/requirements.txt

step "building and packaging the FMUs (cargo build-fmu)"
cargo build-fmu

step "library closed-loop reference for the Python tests"
cargo run --quiet --release --example reference_trace -- target/reference

step "valgrind memcheck (1,000 FMU lifecycles per FMU)"; bash scripts/valgrind.sh

step "Rust tests (cargo test --workspace)"
cargo test --workspace

step "Python tests (pytest tests/python)"
.venv/bin/python -m pytest tests/python -q

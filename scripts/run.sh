#!/usr/bin/env bash
# The README's first command: installs what the build needs where missing (libclang for fmi-sys's
# bindgen, a font for the plot labels), then runs the main command, which builds the FMUs if needed and
# runs the paper's closed loop through them. Arguments go to the main command (try --help).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }
source scripts/system-deps.sh

exec cargo run --release -- "$@"

#!/usr/bin/env bash
# Builds the quadrotor_fmu wheel into target/wheels/ and prints its path: one abi3 wheel (CPython >= 3.10)
# that carries the four FMUs (FMI 2.0 and, in fmi3/, FMI 3.0), the SSP and the scenario files of dist/ and scenarios/ (run
# `cargo build-fmu` first). Used by scripts/test.sh; `pip install target/wheels/quadrotor_fmu-*.whl`
# installs it anywhere.
#
# The extension is linked like the linux64 FMUs, for glibc 2.17 with zig (manylinux2014), and built in
# maturin's target directory for that target, so it shares the cosim dependencies' build with
# `cargo build-fmu`'s x86_64-unknown-linux-gnu builds where their features agree.
set -euo pipefail
cd "$(dirname "$0")/.."

maturin="${MATURIN:-.venv/bin/maturin}"
data=python/quadrotor_fmu/data
for f in QuadrotorAttitude UsdeSmcController AttitudeReference WindDisturbance; do
    for fmu in "dist/$f.fmu" "dist/fmi3/$f.fmu"; do
        [ -f "$fmu" ] || { echo "$fmu is missing: run cargo build-fmu" >&2; exit 1; }
    done
done

# Staged afresh every time (git-ignored; pyproject.toml's `include` puts it in the wheel).
rm -rf "$data"
mkdir -p "$data/scenarios" "$data/fmi3"
cp dist/*.fmu dist/*.ssp "$data/"
cp dist/fmi3/*.fmu "$data/fmi3/"
cp scenarios/*.toml "$data/scenarios/"
commit="$(git rev-parse HEAD 2>/dev/null || echo unknown)"
if [ "$commit" != unknown ] && [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then
    commit="$commit-dirty"
fi
echo "$commit" > "$data/COMMIT"

# zig links for glibc 2.17 (the tools venv .tools of scripts/cross-tools.sh has it). fmi-sys's bindgen
# parses the FMI headers for the explicit target with the include paths maturin's zig support passes,
# which are relative to the working directory (zig reports its lib dir so) and so missing in the build
# script's: give libclang its builtin headers and the host's C headers first, which declare the same
# x86_64-linux-gnu types.
export PATH="$PWD/.tools/bin:$PATH"
bindgen_args="-isystem $(clang -print-resource-dir)/include -isystem /usr/include/x86_64-linux-gnu -isystem /usr/include"
rm -f target/wheels/quadrotor_fmu-*.whl
env "BINDGEN_EXTRA_CLANG_ARGS_x86_64-unknown-linux-gnu=$bindgen_args" "$maturin" build --quiet --release --zig --compatibility manylinux2014 --target x86_64-unknown-linux-gnu \
    -m python/Cargo.toml --out target/wheels >&2
ls target/wheels/quadrotor_fmu-*.whl

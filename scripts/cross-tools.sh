# Sourced by scripts/system-deps.sh: installs what `cargo build-fmu` needs to build the linux64 (glibc
# 2.17), win64 and darwin64 binaries, where missing. Expects `step` and `apt_install` to be defined.
#
# - rustup targets of the four binaries (x86_64/aarch64 macOS, Windows GNU, Linux GNU);
# - Debian's llvm (llvm-lipo-14 joins the two macOS slices; llvm-nm / llvm-objdump for the checks) and
#   gcc-mingw-w64-x86-64 (the win64 linker and its headers for bindgen);
# - ziglang and cargo-zigbuild from PyPI into the tools venv .tools/ (versions in scripts/cross-tools.txt);
#   build-fmu finds them there.

targets="x86_64-unknown-linux-gnu x86_64-pc-windows-gnu x86_64-apple-darwin aarch64-apple-darwin"
missing_targets=""
installed_targets="$(rustup target list --installed)"
for t in $targets; do
    grep -qx "$t" <<<"$installed_targets" || missing_targets="$missing_targets $t"
done
if [ -n "$missing_targets" ]; then
    step "rustup target add$missing_targets"
    # shellcheck disable=SC2086
    rustup target add $missing_targets
fi

# Debian's llvm package: llvm-nm and llvm-objdump (the checks), llvm-lipo-14 (through its llvm-14).
if ! command -v llvm-nm >/dev/null || ! command -v llvm-objdump >/dev/null \
    || ! { command -v llvm-lipo-14 >/dev/null || command -v llvm-lipo >/dev/null; }; then
    apt_install llvm
fi
command -v x86_64-w64-mingw32-gcc >/dev/null || apt_install gcc-mingw-w64-x86-64

if [ ! -x .tools/bin/cargo-zigbuild ] || ! cmp -s scripts/cross-tools.txt .tools/requirements.txt; then
    step "tools venv .tools with ziglang and cargo-zigbuild (scripts/cross-tools.txt)"
    # Debian's python3 has no venv module (ensurepip) without python3-venv.
    python3 -c 'import ensurepip' 2>/dev/null || apt_install python3-venv
    [ -x .tools/bin/python ] || python3 -m venv .tools
    .tools/bin/python -m pip install -q --disable-pip-version-check -r scripts/cross-tools.txt
    cp scripts/cross-tools.txt .tools/requirements.txt
fi

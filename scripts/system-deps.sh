# Sourced by scripts/run.sh and scripts/test.sh: installs the system packages the build needs where
# they are missing (as root with apt-get; otherwise says what to install). Expects `step` to be defined.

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

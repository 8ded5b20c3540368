# Installs the system packages and tools the build needs where they are missing (as root with apt-get;
# otherwise says what to install): libclang, a font, and the cross toolchains of `cargo build-fmu`.
# Sourced by scripts/run.sh and scripts/test.sh; `bash scripts/system-deps.sh` runs it alone.
cd "$(dirname "${BASH_SOURCE[0]}")/.."
type step >/dev/null 2>&1 || step() { printf '\n==> %s\n' "$*"; }

apt_updated=""
# apt_install PACKAGE...: installs Debian packages (one `apt-get update` per run), or says what to install.
apt_install() {
    step "installing $*"
    if [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
        if [ -z "$apt_updated" ]; then
            apt-get update -qq
            apt_updated=1
        fi
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
    else
        echo "missing: install the Debian/Ubuntu packages $* (as root: apt-get install $*)" >&2
        exit 1
    fi
}

# fmi-sys generates its bindings with bindgen, which needs libclang, and for the cross targets also the
# clang driver: bindgen asks it for clang's builtin headers (mm_malloc.h, which MinGW's headers include).
if ! ldconfig -p 2>/dev/null | grep -q 'libclang\(-[0-9.]*\)\?\.so'; then
    apt_install libclang-dev
fi
command -v clang >/dev/null || apt_install clang

# The plots' text is rendered with a TrueType font (DejaVu Sans).
if [ ! -e /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] && [ "$(id -u)" -eq 0 ] && command -v apt-get >/dev/null; then
    apt_install fonts-dejavu-core
fi

# The cross toolchains of the linux64 (glibc 2.17), win64 and darwin64 binaries.
source scripts/cross-tools.sh

#!/usr/bin/env bash
# Installs the Debian packages the project needs, and only those that are
# missing. Quiet and idempotent: every make target that needs packages runs it
# first, so on a fresh Debian 12 machine (as root) `make test` and `make demo`
# are the only commands a newcomer types.
#
# Usage: tools/install-deps.sh [--check] [--fuzz]
#   --check  only report what is missing; exit 1 if anything is.
#   --fuzz   also what make fuzz needs (clang's libFuzzer and sanitizers).
set -euo pipefail

# What each package is for (keep this list and the README in step):
#   g++, make, binutils      the toolchain (binutils: size, ld for the budget)
#   pkg-config               flags for CppUTest and Eigen
#   libcpputest-dev          unit tests (CppUTest 4, with CppUTestExt mocks)
#   libeigen3-dev            fixed-size linear algebra in app/
#   linux-libc-dev           the kernel's V4L2 and termios headers
#   libopencv-dev, libopencv-contrib-dev
#                            tests and benchmarks only: the vision operators are
#                            compared with OpenCV's (HoughLines, ximgproc's
#                            Zhang-Suen and Guo-Hall thinning); never linked
#                            into the firmware
#   systemd                  systemd-analyze, which checks the installed unit
#                            file in make test (works without systemd running)
#   python3-matplotlib, python3-numpy
#                            the plots of a run (tools/plots/plot_run.py, make
#                            demo), run with Debian's /usr/bin/python3
#   clang, libclang-rt-14-dev (--fuzz only)
#                            make fuzz: clang++ with libFuzzer, AddressSanitizer
#                            and UndefinedBehaviorSanitizer (clang's runtime)
PACKAGES=(g++ make binutils pkg-config libcpputest-dev libeigen3-dev linux-libc-dev
          libopencv-dev libopencv-contrib-dev systemd python3-matplotlib python3-numpy)
check_only=0
for arg in "$@"; do
    case $arg in
        --check) check_only=1 ;;
        --fuzz) PACKAGES+=(clang libclang-rt-14-dev) ;;
        *) echo "install-deps: unknown option $arg (--check, --fuzz)" >&2; exit 2 ;;
    esac
done

missing=()
for pkg in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$pkg")
    fi
done

if [ "${#missing[@]}" -eq 0 ]; then
    exit 0
fi

if [ $check_only -eq 1 ]; then
    echo "install-deps: missing: ${missing[*]}" >&2
    exit 1
fi

if [ "$(id -u)" -ne 0 ]; then
    SUDO=sudo
    command -v sudo >/dev/null 2>&1 || {
        echo "install-deps: need root to install: ${missing[*]}" >&2
        exit 1
    }
else
    SUDO=
fi

echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
# The package lists may be absent on a fresh image: update once, quietly.
$SUDO apt-get update -qq >/dev/null 2>&1 || true
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/tmp/b21r-install-deps.log 2>&1; then
    echo "install-deps: apt-get install failed; see /tmp/b21r-install-deps.log" >&2
    tail -n 20 /tmp/b21r-install-deps.log >&2
    exit 1
fi

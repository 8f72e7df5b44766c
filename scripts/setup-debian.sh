#!/usr/bin/env bash
# Installs the Debian packages sok3 needs, if any is missing (Debian bookworm, as root or with sudo).
#   C compiler + CMake           build the kit from generated/ (the default build)
#   GiNaC, CLN, toml++, g++      the generator sok3gen and the 40-digit kernel tests
#   Criterion                    the tests
#   libxxhash-dev                the tests' reference of the ensemble checkpoint's hash (XXH64)
#   gnuplot-nox, GSL             the paper reproduction (figures; GSL's odeiv2 peers)
#   SUNDIALS                     the paper reproduction's CVODE peers (Adams and BDF)
#   OpenMPI                      sok3 ensemble across machines (mpirun -np N sok3 ensemble FILE)
#   HDF5                         sok3 ensemble's samples in HDF5 (output.format = "hdf5")
#   locales                      the locale sources test_locale builds de_DE.UTF-8 from (localedef)
#   clang, libclang-rt-14-dev    the libFuzzer targets of fuzz/ (tests/test_fuzz.sh); bookworm's
#                                clang is 14, and its libFuzzer is in the compiler-rt package
set -euo pipefail
packages=(build-essential cmake pkg-config libginac-dev libcln-dev libtomlplusplus-dev libcriterion-dev libxxhash-dev
          gnuplot-nox libgsl-dev libsundials-dev libopenmpi-dev openmpi-bin libhdf5-dev locales clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-debian: every package is installed" >&2
  exit 0
fi
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "setup-debian: missing packages: ${missing[*]}" >&2
    echo "setup-debian: not root and no sudo: as root, run" >&2
    echo "  apt-get update && apt-get install -y --no-install-recommends ${missing[*]}" >&2
    exit 1
  fi
  sudo=sudo
fi
export DEBIAN_FRONTEND=noninteractive
echo "setup-debian: installing ${#missing[@]} packages: ${missing[*]}" >&2
echo "setup-debian: apt-get update ..." >&2
$sudo apt-get update -qq
echo "setup-debian: apt-get install (with their dependencies; about a minute on a bare machine) ..." >&2
# One line per package unpacked and set up, so that a long install is not silent.
if ! $sudo apt-get install -y -q --no-install-recommends "${missing[@]}" 2>&1 |
     { grep --line-buffered -E '^(Unpacking|Setting up|E:)' || true; } | sed -u 's/^/setup-debian:   /' >&2; then
  echo "setup-debian: apt-get install failed" >&2
  exit 1
fi
echo "setup-debian: done" >&2

#!/usr/bin/env bash
# Installs the Debian packages sok3 needs, if any is missing (Debian bookworm, as root or with sudo).
#   C compiler + CMake           build the kit from generated/ (the default build)
#   GiNaC, CLN, toml++, g++      the generator sok3gen and the 40-digit kernel tests
#   Criterion                    the tests
#   gnuplot-nox, GSL             the paper reproduction and its peers (later issues)
set -euo pipefail
packages=(build-essential cmake pkg-config libginac-dev libcln-dev libtomlplusplus-dev libcriterion-dev
          gnuplot-nox libgsl-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup-debian: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

#!/usr/bin/env bash
# Installs every Debian package that vigil's build, tests and benchmarks need.
# Idempotent: installs only what is missing, and runs `apt-get update` only then.
# Usage: scripts/install-deps.sh [--check]   (--check: list what is missing, exit 1 if anything is)
set -euo pipefail

packages=(
  build-essential   # g++ 12, make
  cmake             # >= 3.25
  pkg-config
  libeigen3-dev     # kernel linear algebra
  libnlopt-cxx-dev  # baseline solver back end (SLSQP)
  libgtest-dev      # tests
  libgmock-dev
  libbenchmark-dev  # bench/
  libyaml-cpp-dev   # scenario files (src/io)
  nlohmann-json3-dev  # mission.json (src/io)
  libcli11-dev      # the command-line tool (apps/vigil)
  libcairo2-dev     # figures (src/plot): one drawing code for PNG, SVG and PDF
  libpng-dev        # figures: PNG encoding
  libfontconfig-dev # figures: releasing the font caches at exit
  fonts-dejavu-core # the figures' font (DejaVu Sans)
  clang-format      # formatting check
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi
if [[ "${1:-}" == "--check" ]]; then
  printf 'missing: %s\n' "${missing[*]}"
  exit 1
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

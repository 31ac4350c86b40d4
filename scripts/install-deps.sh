#!/usr/bin/env bash
# Installs every Debian package that vigil's build, tests and benchmarks need, and the npm
# packages of web/ (uPlot, embedded into the replay page at build time; playwright-core, which
# drives Debian's chromium in the browser test), pinned by web/package-lock.json.
# Idempotent: installs only what is missing, runs `apt-get update` only then, and `npm ci` only
# when web/node_modules is missing or older than web/package-lock.json.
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
  clang             # the sanitizer build (make asan) and the libFuzzer targets (fuzz/)
  libclang-rt-14-dev  # clang 14's runtimes: AddressSanitizer, UBSan, libFuzzer
  chromium          # the replay page's browser test (tests/browser)
  chromium-driver
)
# node and npm: Debian's, unless an npm is already on PATH (e.g. a newer node from elsewhere,
# which Debian's nodejs package would conflict with).
if ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

web="$(cd "$(dirname "$0")/.." && pwd)/web"
# npm writes node_modules/.package-lock.json at every install: older than the lock file means the
# lock changed since.
npm_stale() {
  [[ ! -f "$web/node_modules/.package-lock.json" ]] ||
    [[ "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]]
}

if [[ "${1:-}" == "--check" ]]; then
  if npm_stale; then missing+=("web/node_modules (npm ci)"); fi
  if [[ ${#missing[@]} -eq 0 ]]; then exit 0; fi
  printf 'missing: %s\n' "${missing[*]}"
  exit 1
fi

if [[ ${#missing[@]} -gt 0 ]]; then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if npm_stale; then
  echo "install-deps: npm ci in web/ (uPlot, playwright-core)"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
  touch "$web/node_modules/.package-lock.json"
fi

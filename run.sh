#!/usr/bin/env bash
# smoothsim's two commands (see README.md):
#   ./run.sh test         install missing Debian packages, configure, build, run the whole ctest suite
#   ./run.sh experiments  same set-up, then run the main job (Experiments I-III) into out/
# Environment: BUILD_DIR (default build), JOBS (default nproc), CI=true turns warnings into errors.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

# Every Debian package the build, the tests and the experiments need.
PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev libfftw3-dev libhdf5-dev libopencv-dev
  catch2 libcli11-dev libfmt-dev libtomlplusplus-dev nlohmann-json3-dev
  libplplot-dev plplot-driver-cairo libbenchmark-dev
  openmpi-bin libopenmpi-dev  # smoothsim sweep across processes/machines (mpirun)
  libceres-dev                # bench: our LM/CILM against Ceres Solver on the same problem
  clang libclang-rt-14-dev    # libFuzzer targets and the sanitizer build
  chromium  # the report test renders the page headless
)

log() { printf '[run.sh] %s\n' "$*" >&2; }

install_missing_packages() {
  local missing=()
  for pkg in "${PACKAGES[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$pkg")
    fi
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  log "installing missing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}" >/dev/null
}

build() {
  install_missing_packages
  local werror=OFF
  [ "${CI:-}" = "true" ] && werror=ON
  log "configuring ($BUILD_DIR, Release, -Werror=$werror)"
  cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSMOOTHSIM_WERROR="$werror" >/dev/null
  log "building with $JOBS jobs"
  local start=$SECONDS
  cmake --build "$BUILD_DIR" -j "$JOBS"
  log "build finished in $((SECONDS - start)) s"
}

# The main job: Experiments I-III end to end at default fidelity into out/experiments (summary.json,
# experiments.h5, report/index.html); the command prints our table beside the paper's and the
# report's path. Then the calibration comparison (paper Fig 4-6, Table 4) into out/calibration.
run_experiments() {
  local bin="$BUILD_DIR/bin/smoothsim" start=$SECONDS
  mkdir -p out
  log "Experiments I-III (default fidelity) -> out/experiments"
  "$bin" experiment run all --force --out out/experiments   # reruns replace the outputs
  log "calibration comparison -> out/calibration"
  "$bin" experiment calibration --force --out out/calibration
  log "done in $((SECONDS - start)) s; open out/experiments/report/index.html"
}

case "${1:-}" in
  test)
    build
    log "running the ctest suite"
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  experiments)
    build
    run_experiments
    ;;
  *)
    echo "usage: ./run.sh test | ./run.sh experiments" >&2
    exit 2
    ;;
esac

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

# The main job. Until `smoothsim experiment run all` (issue 8) exists, this runs every stage of the
# pipeline that does exist, each into its own folder of out/, and says what it ran and skipped.
run_experiments() {
  local bin="$BUILD_DIR/bin/smoothsim" ran=() skipped=()
  mkdir -p out
  # has CMD [SUB]: the subcommand is listed in its parent's --help (CLI11 prints "  name  text").
  has() {
    local parent=("${@:1:$#-1}") name="${!#}"
    "$bin" "${parent[@]}" --help 2>/dev/null | grep -Eq "^[[:space:]]+${name}([[:space:]]|$)"
  }
  if has experiment run; then
    "$bin" experiment run all --out out/experiments
    ran+=("experiment run all -> out/experiments")
  else
    skipped+=("Experiments I-III end to end (smoothsim experiment run; issue 8 not built yet)")
    if has experiment calibration; then
      "$bin" experiment calibration --out out/calibration
      ran+=("calibration comparison (paper Fig 4-6, Table 4) -> out/calibration")
    else
      skipped+=("calibration comparison (smoothsim experiment calibration)")
    fi
    if has toolpath; then
      for e in I II III; do
        "$bin" toolpath --experiment "$e" --out "out/toolpath_$e"
        ran+=("toolpath of Experiment $e (paper Fig 7-9) -> out/toolpath_$e")
      done
    else
      skipped+=("toolpath execution and compensation (smoothsim toolpath)")
    fi
    if has simulate && [ -f experiments/configs/simulate_example.toml ]; then
      "$bin" simulate --config experiments/configs/simulate_example.toml --out out/simulate
      ran+=("removal simulation of experiments/configs/simulate_example.toml -> out/simulate")
    else
      skipped+=("removal simulation (smoothsim simulate)")
    fi
    if has measure && [ -f tests/data/sample_metropro.dat ]; then
      "$bin" measure tests/data/sample_metropro.dat --out out/measure_sample
      ran+=("metrology of the MetroPro sample -> out/measure_sample")
    else
      skipped+=("metrology (smoothsim measure)")
    fi
  fi
  log "ran:"
  for r in "${ran[@]}"; do log "  - $r"; done
  if [ ${#skipped[@]} -gt 0 ]; then
    log "not run (not built yet):"
    for s in "${skipped[@]}"; do log "  - $s"; done
  fi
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

#!/usr/bin/env bash
# smoothsim's two commands (see README.md):
#   ./run.sh test         install missing Debian packages, configure, build, run the whole ctest suite
#   ./run.sh experiments  same set-up, building only the smoothsim binary (and what it links),
#                         then run the main job (Experiments I-III) into out/
#   ./run.sh sanitize     build in build-asan with AddressSanitizer + UBSan, run the unit tests
#   ./run.sh fuzz         build the libFuzzer targets with clang in build-fuzz, run their
#                         regression inputs, then fuzz each target for FUZZ_SECONDS (default 20)
# Environment: BUILD_DIR (default build), JOBS (default nproc), CI=true turns warnings into errors.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"

BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

# The Debian packages of `./run.sh experiments`: the compiler, the build tools and what the
# smoothsim binary links (nothing of the tests, benchmarks or fuzzing: a fresh start downloads
# ~290 MB instead of ~590 MB, BENCHMARKS.md "Time to an answer").
EXPERIMENT_PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libfftw3-dev libhdf5-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev  # not libopencv-dev: cmake/OpenCV.cmake
  libcli11-dev libfmt-dev libtomlplusplus-dev nlohmann-json3-dev
  libplplot-dev plplot-driver-cairo
  openmpi-bin libopenmpi-dev  # smoothsim sweep across processes/machines (mpirun)
)
# And the rest: every package the tests, the benchmarks, the sanitizer build and fuzzing need.
PACKAGES=(
  "${EXPERIMENT_PACKAGES[@]}"
  libopencv-dev  # OpenCV's CMake package (and every other OpenCV module)
  catch2 libbenchmark-dev
  libceres-dev                # bench: our LM/CILM against Ceres Solver on the same problem
  python3                     # bench/summarize.py (standard library only): the benchmark table
  clang libclang-rt-14-dev    # libFuzzer targets and the sanitizer build
  chromium  # the report test renders the page headless
)

log() { printf '[run.sh] %s\n' "$*" >&2; }

# install_missing_packages [package...] (default: PACKAGES): apt-get those not installed yet.
install_missing_packages() {
  local missing=() wanted=("$@")
  [ ${#wanted[@]} -eq 0 ] && wanted=("${PACKAGES[@]}")
  for pkg in "${wanted[@]}"; do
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

# build [extra cmake arguments]: install PACKAGES (or BUILD_PACKAGES, the name of another list),
# configure (Release unless the arguments say otherwise) and build BUILD_TARGET (default:
# everything). A new build directory uses Ninja (it keeps both cores busy across targets); an
# existing one keeps the generator it was made with.
build() {
  local -n packages=${BUILD_PACKAGES:-PACKAGES}
  install_missing_packages "${packages[@]}"
  local werror=OFF generator=()
  [ "${CI:-}" = "true" ] && werror=ON
  [ -f "$BUILD_DIR/CMakeCache.txt" ] || generator=(-G Ninja)
  log "configuring ($BUILD_DIR, -Werror=$werror${*:+, $*})"
  cmake "${generator[@]}" -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSMOOTHSIM_WERROR="$werror" \
    "$@" >/dev/null
  log "building ${BUILD_TARGET:-all targets} with $JOBS jobs"
  local start=$SECONDS
  cmake --build "$BUILD_DIR" -j "$JOBS" ${BUILD_TARGET:+--target "$BUILD_TARGET"}
  log "build finished in $((SECONDS - start)) s"
}

# Any sanitizer finding is fatal, with a stack trace (for the sanitize and fuzz modes).
sanitizer_environment() {
  export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
  # Third-party process-lifetime caches (fontconfig) are not leaks of ours: tests/sanitizers/.
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0}
}

# The unit tests under ASan + UBSan (gcc, -O1 with asserts on, no benchmarks). Not run here:
#   label "browser": headless Chromium renders the report (a browser, not our code, under test).
run_sanitize() {
  sanitizer_environment
  BUILD_DIR=build-asan build -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSMOOTHSIM_SANITIZE=ON -DSMOOTHSIM_BUILD_BENCH=OFF
  log "running the ctest suite under ASan + UBSan"
  local start=$SECONDS
  ctest --test-dir build-asan --output-on-failure -j "$JOBS" -LE browser
  log "sanitized tests finished in $((SECONDS - start)) s"
}

# libFuzzer targets (tests/fuzz/fuzz_<name>.cpp): clang, -fsanitize=fuzzer,address,undefined.
# Each target first runs every file of tests/fuzz/regressions/<name>/, then fuzzes from its seeds
# (tests/fuzz/corpus/<name>/; new inputs go to build-fuzz/corpus/<name>/) for FUZZ_SECONDS.
# Crashing inputs are written to build-fuzz/artifacts/. Warnings are the gcc build's business.
run_fuzz() {
  sanitizer_environment
  install_missing_packages
  local dir=build-fuzz seconds=${FUZZ_SECONDS:-20} start=$SECONDS failed=()
  log "configuring ($dir, clang++, libFuzzer + ASan + UBSan)"
  # Neither precompiled headers nor unity builds here: this build also checks that every source
  # includes what it uses.
  CI= CXX=clang++ cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" -DSMOOTHSIM_FUZZ=ON -DSMOOTHSIM_WERROR=OFF \
    -DSMOOTHSIM_BUILD_TESTS=OFF -DSMOOTHSIM_BUILD_BENCH=OFF -DSMOOTHSIM_PCH=OFF \
    -DSMOOTHSIM_UNITY=OFF >/dev/null
  CI= cmake --build "$dir" -j "$JOBS" --target fuzz_all
  log "fuzz targets built in $((SECONDS - start)) s"
  mkdir -p "$dir/artifacts"
  # The targets write each input to a scratch file: keep that in memory where possible.
  [ -d /dev/shm ] && [ -w /dev/shm ] && export TMPDIR=${TMPDIR:-/dev/shm}
  for src in tests/fuzz/fuzz_*.cpp; do
    local name bin regressions=()
    name=$(basename "$src" .cpp)
    name=${name#fuzz_}
    bin="$dir/bin/fuzz_$name"
    shopt -s nullglob
    regressions=(tests/fuzz/regressions/"$name"/*)
    shopt -u nullglob
    if [ ${#regressions[@]} -gt 0 ]; then
      log "fuzz_$name: ${#regressions[@]} regression inputs"
      "$bin" -rss_limit_mb=2048 -timeout=10 "${regressions[@]}" >"$dir/artifacts/$name.regressions.log" 2>&1 \
        || { failed+=("$name (regressions, see $dir/artifacts/$name.regressions.log)"); continue; }
    fi
    mkdir -p "$dir/corpus/$name"
    log "fuzz_$name: fuzzing for $seconds s"
    # -seed=1: the same mutation sequence every run, so a CI failure reproduces.
    if ! "$bin" -seed=1 -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
        -artifact_prefix="$dir/artifacts/$name-" "$dir/corpus/$name" "tests/fuzz/corpus/$name" \
        >"$dir/artifacts/$name.log" 2>&1; then
      tail -n 40 "$dir/artifacts/$name.log" >&2
      failed+=("$name (see $dir/artifacts/$name.log)")
    else
      grep -E '^#[0-9]+.*DONE|stat::number_of_executed_units|stat::average_exec_per_sec' \
        "$dir/artifacts/$name.log" | tr '\n' ' ' >&2
      echo >&2
    fi
  done
  log "fuzzing finished in $((SECONDS - start)) s"
  if [ ${#failed[@]} -gt 0 ]; then
    log "fuzz targets that crashed: ${failed[*]}"
    return 1
  fi
}

# The main job: Experiments I-III end to end at default fidelity into out/experiments (summary.json,
# experiments.h5, report/index.html); the command prints our table beside the paper's and the
# report's path. Then the calibration comparison (paper Fig 4-6, Table 4) into out/calibration,
# and the example from real inputs only (experiments/configs/irb120_measured.toml) into out/irb120.
run_experiments() {
  local bin="$BUILD_DIR/bin/smoothsim" start=$SECONDS
  mkdir -p out
  log "Experiments I-III (default fidelity, height references nominal and touch_off) -> out/experiments"
  "$bin" experiment run all --height-reference both --force --out out/experiments   # reruns replace the outputs
  log "calibration comparison -> out/calibration"
  "$bin" experiment calibration --force --out out/calibration
  log "real inputs only: IRB120 from FARO data, the MetroPro map as the start surface -> out/irb120"
  "$bin" experiment run --config experiments/configs/irb120_measured.toml --height-reference both \
    --force --out out/irb120
  log "done in $((SECONDS - start)) s; open out/experiments/report/index.html"
}

case "${1:-}" in
  test)
    build -DSMOOTHSIM_BUILD_TESTS=ON -DSMOOTHSIM_BUILD_BENCH=ON
    log "running the ctest suite"
    ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS"
    ;;
  experiments)
    # Only the binary: neither the tests nor the benchmarks are configured (nor their packages).
    BUILD_PACKAGES=EXPERIMENT_PACKAGES BUILD_TARGET=smoothsim build \
      -DSMOOTHSIM_BUILD_TESTS=OFF -DSMOOTHSIM_BUILD_BENCH=OFF
    run_experiments
    ;;
  sanitize)
    run_sanitize
    ;;
  fuzz)
    run_fuzz
    ;;
  *)
    echo "usage: ./run.sh test | ./run.sh experiments | ./run.sh sanitize | ./run.sh fuzz" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# Runs every benchmark executable (Google Benchmark JSON into a run directory), the whole
# `smoothsim experiment run all` at default fidelity and with --quick (into a temporary directory),
# samples the 1-min load average every 2 s meanwhile, and prints one summary table: figure, value,
# unit, peer/floor, ratio, load (bench/summarize.py). See BENCHMARKS.md.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: bench/run_all.sh [--build-dir DIR] [--out DIR] [--smoke] [--no-experiments]

  --build-dir DIR   build tree with bin/*_bench and bin/smoothsim (default: build)
  --out DIR         where the JSON, console logs, load samples and summary.md go
                    (default: a new directory under ${TMPDIR:-/tmp}); kept afterwards
  --smoke           each executable runs only its cheap benchmarks once (the bench-smoke ctest,
                    < 20 s); no experiment run; figures that were filtered out print "-"
  --no-experiments  skip the two `smoothsim experiment run all` runs

Full run: several minutes (removal Exp I group x3, the calibration comparison, experiment run
all twice). Prints the table to stdout and writes it to OUT/summary.md; exits non-zero if a
benchmark fails or a figure is missing.
EOF
}

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
build_dir="$root/build"
out_dir=""
smoke=false
experiments=true
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="${2:?--build-dir needs a directory}"; shift 2 ;;
    --out) out_dir="${2:?--out needs a directory}"; shift 2 ;;
    --smoke) smoke=true; experiments=false; shift ;;
    --no-experiments) experiments=false; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "run_all.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
bin="$build_dir/bin"
[ -d "$bin" ] || { echo "run_all.sh: $bin: no such directory (build first)" >&2; exit 2; }
if [ -z "$out_dir" ]; then
  out_dir="$(mktemp -d "${TMPDIR:-/tmp}/smoothsim-bench.XXXXXX")"
else
  mkdir -p "$out_dir"
fi

# What --smoke runs of each executable (Google Benchmark --benchmark_filter): the cheap cases.
declare -A smoke_filter=(
  [kinematics_bench]='BM_ToolPose$|BM_PositionParameterJacobian$'
  [toolpath_bench]='BM_RasterExpI|BM_IkPerPoint_Nominal'
  [calibration_bench]='BM_Objective120|BM_Jacobian120|BM_SolveLm120'
  [metrology_bench]='BM_Statistics2048'
  [removal_bench]='BM_MidSize/0'
  [ceres_bench]='BM_CeresVsOurs_Tx200_120'
)

# Load samples in the background (epoch seconds, 1-min load average) until we exit.
( while :; do echo "$(date +%s.%N) $(cut -d' ' -f1 /proc/loadavg)"; sleep 2; done ) \
  > "$out_dir/load.log" &
sampler=$!
trap 'kill "$sampler" 2>/dev/null || true' EXIT

: > "$out_dir/phases.tsv"
failed=()
shopt -s nullglob
benches=("$bin"/*_bench)
[ ${#benches[@]} -gt 0 ] || { echo "run_all.sh: no $bin/*_bench executables" >&2; exit 2; }
for exe in "${benches[@]}"; do
  name="$(basename "$exe")"
  args=(--benchmark_out="$out_dir/$name.json" --benchmark_out_format=json)
  if $smoke; then
    args+=(--benchmark_filter="${smoke_filter[$name]:-.}" --benchmark_min_time=0.01)
  fi
  echo "[run_all] $name" >&2
  t0=$(date +%s.%N)
  if ! "$exe" "${args[@]}" > "$out_dir/$name.txt" 2>&1; then
    failed+=("$name")
    echo "[run_all] $name failed; its output: $out_dir/$name.txt" >&2
  fi
  echo "$name $t0 $(date +%s.%N)" >> "$out_dir/phases.tsv"
done

if $experiments; then
  smoothsim="$bin/smoothsim"
  [ -x "$smoothsim" ] || { echo "run_all.sh: $smoothsim missing (build target smoothsim)" >&2; exit 2; }
  : > "$out_dir/experiments.tsv"
  for fidelity in quick default; do
    dir="$out_dir/experiment_$fidelity"   # must not exist yet: the CLI does not overwrite
    rm -rf "$dir"
    flags=(experiment run all --out "$dir" --quiet --configs "$root/experiments/configs")
    [ "$fidelity" = quick ] && flags+=(--quick)
    echo "[run_all] smoothsim experiment run all ($fidelity)" >&2
    t0=$(date +%s.%N)
    if ! (cd "$root" && "$smoothsim" "${flags[@]}") > "$out_dir/experiment_$fidelity.txt" 2>&1; then
      failed+=("experiment run all ($fidelity)")
      echo "[run_all] experiment run all ($fidelity) failed: $out_dir/experiment_$fidelity.txt" >&2
      continue
    fi
    t1=$(date +%s.%N)
    printf '%s\t%s\t%s\n' "$fidelity" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", b - a }')" "$dir/summary.json" \
      >> "$out_dir/experiments.tsv"
    echo "experiment_$fidelity $t0 $t1" >> "$out_dir/phases.tsv"
  done
fi

kill "$sampler" 2>/dev/null || true
summary_args=("$out_dir")
$smoke && summary_args+=(--smoke)
status=0
{
  echo "# smoothsim benchmarks, $(date -u '+%Y-%m-%d %H:%M UTC')"
  echo
  echo "Machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores;" \
       "git $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)" \
       "$(git -C "$root" diff --quiet 2>/dev/null || echo '(with uncommitted changes)');" \
       "load = 1-min load average, min-max while the figure's program ran."
  echo
} > "$out_dir/summary.md"
/usr/bin/python3 "$here/summarize.py" "${summary_args[@]}" >> "$out_dir/summary.md" || status=$?
cat "$out_dir/summary.md"
echo "[run_all] run directory: $out_dir" >&2
if [ ${#failed[@]} -gt 0 ]; then
  echo "[run_all] failed: ${failed[*]}" >&2
  exit 1
fi
exit "$status"

#!/usr/bin/env bash
# Two runs into one --out DIR (common/io/output_dir.hpp OutputDirLock): while a first
# `experiment run III --quick` (then a first `sweep --quick`) holds DIR's lock, a second run of
# the same command into DIR (with or without --force) exits 2 with the one line
# "smoothsim: error: DIR: in use by process PID (lock file DIR/.smoothsim.lock)" naming the
# first process, and writes nothing.
# Usage: output_lock_test.sh SMOOTHSIM CONFIG_DIR SCRATCH_DIR
set -u
bin=$1 configs=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fail() { echo "output_lock_test: FAILED: $*" >&2; [ -n "${pid:-}" ] && kill "$pid" 2>/dev/null; exit 1; }

# check_second_run_refused NAME ARGS...: ARGS (without --out) run twice into one DIR at once.
check_second_run_refused() {
  local name=$1 out=$scratch/$1
  shift
  "$bin" "$@" --out "$out" >/dev/null 2>"$scratch/$name.first.log" &
  pid=$!
  until [ -e "$out/.smoothsim.lock" ]; do
    kill -0 "$pid" 2>/dev/null || fail "$name: the first run ended before it locked $out: $(cat "$scratch/$name.first.log")"
    sleep 0.01
  done
  local expected="smoothsim: error: $out: in use by process $pid (lock file $out/.smoothsim.lock)"
  for force in "" --force; do
    "$bin" "$@" --out "$out" $force >/dev/null 2>"$scratch/$name.second.log"
    status=$?
    kill -0 "$pid" 2>/dev/null || fail "$name: the first run ended before the second was checked (status $status)"
    [ "$status" -eq 2 ] || fail "$name: second run ${force:-without --force}: exit $status, expected 2"
    [ "$(cat "$scratch/$name.second.log")" = "$expected" ] ||
      fail "$name: second run ${force:-without --force}: stderr '$(cat "$scratch/$name.second.log")', expected '$expected'"
  done
  kill "$pid"
  wait "$pid"
  echo "output_lock_test: ok, a second $name into a locked directory exits 2 naming process $pid"
  pid=
}

check_second_run_refused experiment_run experiment run III --quick --quiet --configs "$configs"
check_second_run_refused sweep sweep --config "$configs/sweep_example.toml" --quick --quiet

#!/bin/sh
# run_fuzzer.sh FUZZER CORPUS REGRESSIONS WORK [DICT]: what `ctest -L fuzz` runs per target.
# Replays every checked-in regression input first (each must pass), then fuzzes a fresh copy
# of the seed corpus for CLEARFLOW_FUZZ_SECONDS (default 20) seconds, so new corpus files and
# crash artifacts land under WORK in the build tree, never in the source tree.
set -eu
fuzzer=$1 corpus=$2 regressions=$3 work=$4 dict=${5:-}
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
cp "$corpus"/* "$work/corpus/"
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  "$fuzzer" -timeout=2 -rss_limit_mb=2048 "$regressions"/*
fi
set -- -max_total_time="${CLEARFLOW_FUZZ_SECONDS:-20}" -timeout=2 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$work/artifacts/"
[ -n "$dict" ] && set -- "$@" -dict="$dict"
exec "$fuzzer" "$@" "$work/corpus"

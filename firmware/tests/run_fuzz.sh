#!/usr/bin/env bash
# run_fuzz.sh CLANG FIRMWARE_DIR WORK_DIR SECONDS: build the frame fuzzer (fuzz_frames.c) with
# libFuzzer+ASan+UBSan and run it for a bounded time, starting from the checked-in seed corpus
# (tests/fuzz_corpus/: valid and near-valid frames, written by make_fuzz_corpus.c), copied into WORK_DIR so
# that the inputs libFuzzer adds stay out of the source tree. Writes WORK_DIR/fuzz.json (seconds,
# executions, seed and final corpus sizes) and fails on any crash or invariant violation.
set -euo pipefail
clang=$1; fw=$2; work=$3; secs=$4
rm -rf "$work/corpus"
mkdir -p "$work/corpus"
"$clang" -std=c11 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -I"$fw/include" \
  "$fw/tests/fuzz_frames.c" "$fw/src/joint_controller.c" "$fw/src/protocol.c" "$fw/host/config_host.c" -lm \
  -o "$work/fuzz_frames"
seeds=$(find "$fw/tests/fuzz_corpus" -type f | wc -l)
((seeds > 0)) || { echo "run_fuzz: no seed corpus in $fw/tests/fuzz_corpus" >&2; exit 1; }
cp "$fw"/tests/fuzz_corpus/* "$work/corpus/"
"$work/fuzz_frames" -max_total_time="$secs" -max_len=256 -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" >"$work/fuzz.log" 2>&1 || {
  tail -n 40 "$work/fuzz.log" >&2
  echo "run_fuzz: the fuzzer found a failing input (log: $work/fuzz.log)" >&2
  exit 1
}
tail -n 12 "$work/fuzz.log"
execs=$(sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$work/fuzz.log")
[[ -n "$execs" ]] || { echo "run_fuzz: no execution count in $work/fuzz.log" >&2; exit 1; }
final=$(find "$work/corpus" -type f | wc -l)
printf '{"seconds": %s, "executions": %s, "seed_corpus": %s, "final_corpus": %s}\n' "$secs" "$execs" "$seeds" "$final" \
  >"$work/fuzz.json"
echo "fuzz: $execs executions in $secs s, corpus $seeds seeds -> $final inputs"

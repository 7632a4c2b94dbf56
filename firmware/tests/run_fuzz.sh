#!/usr/bin/env bash
# run_fuzz.sh CLANG FIRMWARE_DIR WORK_DIR SECONDS: build the frame fuzzer with libFuzzer+ASan+UBSan and run
# it for a bounded time from a seed corpus of valid frames.
set -euo pipefail
clang=$1; fw=$2; work=$3; secs=$4
mkdir -p "$work/corpus"
"$clang" -std=c11 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -I"$fw/include" \
  "$fw/tests/fuzz_frames.c" "$fw/src/joint_controller.c" "$fw/src/protocol.c" "$fw/host/config_host.c" -lm \
  -o "$work/fuzz_frames"
# Seeds: a valid command frame, a valid state frame, an empty input.
"$clang" -std=c11 -I"$fw/include" -x c - "$fw/src/protocol.c" "$fw/src/joint_controller.c" -o "$work/make_seeds" <<'C'
#include <stdio.h>
#include "dmc_fw/protocol.h"
int main(int argc, char** argv) {
  (void)argc;
  uint8_t b[64];
  dmc_fw_command c = {7, DMC_FW_MODE_CURRENT_TORQUE, 0, 1 << 22, 1 << 15, 5 << 16, 20 << 16, 1 << 16};
  size_t n = dmc_fw_encode_command(&c, 0, b, sizeof b);
  char path[512];
  snprintf(path, sizeof path, "%s/cmd", argv[1]);
  FILE* f = fopen(path, "wb"); fwrite(b, 1, n, f); fclose(f);
  dmc_fw_state_frame s = {0, 7, 3, 0, 0, 0, 1234, 1, 2, 3, 4};
  n = dmc_fw_encode_state(&s, b, sizeof b);
  snprintf(path, sizeof path, "%s/state", argv[1]);
  f = fopen(path, "wb"); fwrite(b, 1, n, f); fclose(f);
  return 0;
}
C
"$work/make_seeds" "$work/corpus"
"$work/fuzz_frames" -max_total_time="$secs" -max_len=256 -print_final_stats=1 "$work/corpus" 2>&1 | tail -n 12

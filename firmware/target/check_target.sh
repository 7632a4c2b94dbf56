#!/usr/bin/env bash
# Cortex-M check of the joint controller (ctest: target.cortex_m3 / target.cortex_m4).
#
#   check_target.sh CPU HOST_RUNNER PLUGIN WORKDIR
#     CPU          m3 (qemu mps2-an385) or m4 (qemu mps2-an386)
#     HOST_RUNNER  the host build of vector_runner.c (dmc_fw_vector_runner)
#     PLUGIN       the qemu instruction-count plugin (libdmc_qemu_insn_plugin.so); used for m4 only
#     WORKDIR      scratch directory (the target build goes to WORKDIR/build)
#
# 1. configures and builds firmware/target with cmake/arm-none-eabi.cmake;
# 2. the controller objects reference no external symbol except memcpy/memset (no __aeabi_* soft-float or
#    64-bit division helpers, no libc), have no .data/.bss, and take <= 8192 bytes of flash (text+rodata);
# 3. runs vector_runner.elf under qemu and the host runner; the outputs must be identical byte for byte;
# 4. m4: reruns with the plugin counting instructions in [__dmc_fw_tick_text_start, __dmc_fw_tick_text_end)
#    (scenario average), then runs steady_<mode>.elf for every mode counting the whole controller text;
#    insn_per_joint_tick is the worst steady mode (friction compensation on counts as a mode), profiled per
#    stage (insn_profile.py), asserted against the budget (DMC_FW_INSN_BUDGET, default 300), with the target's
#    struct sizes against 256 B; everything measured goes to WORKDIR/fw_cost.json.
set -euo pipefail

die() {
  echo "check_target: FAIL: $*" >&2
  exit 1
}

[[ $# -eq 4 ]] || { echo "usage: $0 m3|m4 HOST_RUNNER PLUGIN WORKDIR" >&2; exit 2; }
cpu=$1 host_runner=$2 plugin=$3 workdir=$4
case "$cpu" in
  m3) dmc_cpu=cortex-m3 machine=mps2-an385 ;;
  m4) dmc_cpu=cortex-m4 machine=mps2-an386 ;;
  *) echo "check_target: CPU must be m3 or m4, not '$cpu'" >&2; exit 2 ;;
esac

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$here/../.." && pwd)
flash_budget=8192
insn_budget=${DMC_FW_INSN_BUDGET:-300} # per joint tick, worst steady mode (4,200 cycles at 168 MHz / 14 joints)
ram_budget=256                          # bytes per joint, state and configuration each
steady_modes="current_torque_fc current_torque position damp off"
qemu_timeout=${DMC_QEMU_TIMEOUT:-300}

cmake=${DMC_CMAKE:-cmake} # ctest passes its own cmake
for tool in "$cmake" arm-none-eabi-gcc arm-none-eabi-nm arm-none-eabi-size arm-none-eabi-addr2line qemu-system-arm cmp \
  python3; do
  command -v "$tool" >/dev/null || die "'$tool' not found in PATH"
done
[[ -x "$host_runner" ]] || die "host runner '$host_runner' is not an executable"
if [[ "$cpu" == m4 ]]; then [[ -f "$plugin" ]] || die "qemu plugin '$plugin' not found"; fi

mkdir -p "$workdir"
workdir=$(cd "$workdir" && pwd)
build=$workdir/build
echo "== $cpu: $dmc_cpu on qemu $machine, work directory $workdir"

# --- 1. build ---------------------------------------------------------------------------------------------
# The host build's flags (e.g. sanitizers from the environment) must not leak into the bare-metal build.
unset CFLAGS CPPFLAGS LDFLAGS CC
generator=()
if [[ ! -f "$build/CMakeCache.txt" && -z "${CMAKE_GENERATOR:-}" ]] && command -v ninja >/dev/null; then
  generator=(-G Ninja)
fi
if ! "$cmake" -S "$here" -B "$build" "${generator[@]}" -DCMAKE_TOOLCHAIN_FILE="$repo/cmake/arm-none-eabi.cmake" \
     -DDMC_CPU="$dmc_cpu" >"$workdir/configure.log" 2>&1; then
  cat "$workdir/configure.log" >&2
  die "configuring the target project failed (log: $workdir/configure.log)"
fi
build_target() { # build_target TARGET LOG
  if ! "$cmake" --build "$build" --target "$1" >"$2" 2>&1; then
    cat "$2" >&2
    die "building $1 for $dmc_cpu failed (log: $2)"
  fi
}
# The controller objects first: they are checked before anything is linked against them.
build_target dmc_fw_controller "$workdir/build_controller.log"
mapfile -t objs <"$build/controller_objects.txt"
[[ ${#objs[@]} -eq 2 ]] || die "expected the 2 controller objects in $build/controller_objects.txt"
for o in "${objs[@]}"; do [[ -f "$o" ]] || die "controller object $o missing"; done

# --- 2. external references and sizes ---------------------------------------------------------------------
bad=""
for o in "${objs[@]}"; do
  while read -r sym; do
    [[ -z "$sym" ]] && continue
    case "$sym" in
      memcpy | memset) ;;
      *) bad+="  $(basename "$o"): $sym"$'\n' ;;
    esac
  done < <(arm-none-eabi-nm -u "$o" | awk '{print $NF}')
done
# Symbols of the two objects that one of them defines are not external.
defined=$(arm-none-eabi-nm --defined-only "${objs[@]}" | awk 'NF==3{print $3}' | sort -u)
if [[ -n "$bad" ]]; then
  offenders=""
  while IFS= read -r line; do
    [[ -z "$line" ]] && continue
    sym=${line##*: }
    grep -qxF "$sym" <<<"$defined" || offenders+="$line"$'\n'
  done <<<"$bad"
  if [[ -n "$offenders" ]]; then
    printf '%s' "$offenders" >&2
    die "the controller objects reference external symbols (only memcpy/memset are allowed): no soft-float," \
        "64-bit division or libc helpers may be needed by the tick"
  fi
fi
echo "external references: only memcpy/memset allowed -- ok ($(arm-none-eabi-nm -u "${objs[@]}" | awk 'NF>=2{print $NF}' | sort -u | tr '\n' ' '))"

flash=0 ram=0
printf '%-28s %8s %8s %8s %8s\n' object text rodata data bss
for o in "${objs[@]}"; do
  read -r t r d b < <(arm-none-eabi-size -A "$o" | awk '
    $1 ~ /^\.text/ {t += $2} $1 ~ /^\.rodata/ {r += $2} $1 ~ /^\.data/ {d += $2} $1 ~ /^\.bss/ || $1 == "COMMON" {b += $2}
    END {printf "%d %d %d %d\n", t, r, d, b}')
  printf '%-28s %8d %8d %8d %8d\n' "$(basename "$o")" "$t" "$r" "$d" "$b"
  flash=$((flash + t + r))
  ram=$((ram + d + b))
done
echo "controller flash (text+rodata): $flash bytes (budget $flash_budget); static RAM (data+bss): $ram bytes"
# Stack frames (-fstack-usage) of the controller's functions.
while IFS= read -r su; do
  sed 's/^.*\/\([^/]*:\)/\1/' "$su" | awk '{printf "  stack %-44s %5d bytes %s\n", $1, $2, $3}'
done < <(find "$build/CMakeFiles/dmc_fw_controller.dir" -name '*.su' | sort)
((flash <= flash_budget)) || die "controller flash $flash bytes exceeds the $flash_budget-byte budget"
((ram == 0)) || die "the controller has $ram bytes of static data (.data/.bss): it must have no globals"

build_target vector_runner.elf "$workdir/build_runner.log"
if [[ "$cpu" == m4 ]]; then
  for m in $steady_modes; do build_target "steady_$m.elf" "$workdir/build_steady_$m.log"; done
fi
grep -A3 'dmc_fw controller objects' "$workdir/build_runner.log" || true
elf=$build/vector_runner.elf
[[ -f "$elf" ]] || die "no $elf after the build"

# --- 3. qemu run vs host run ------------------------------------------------------------------------------
run_qemu() { # run_qemu OUTPUT LOG [extra qemu args...]
  local out=$1 log=$2
  shift 2
  rm -f "$out"
  local rc=0
  timeout "$qemu_timeout" qemu-system-arm -M "$machine" -nographic -monitor none -serial null \
    -chardev "file,id=semihost,path=$out" -semihosting-config enable=on,target=native,chardev=semihost \
    "$@" -kernel "$elf" </dev/null >"$log" 2>&1 || rc=$?
  return $rc
}

target_out=$workdir/target_$cpu.txt
host_out=$workdir/host.txt
rc=0
run_qemu "$target_out" "$workdir/qemu.log" || rc=$?
if ((rc != 0)); then
  cat "$workdir/qemu.log" >&2
  [[ -f "$target_out" ]] && tail -n 5 "$target_out" >&2
  ((rc == 124)) && die "qemu timed out after ${qemu_timeout}s"
  die "vector_runner.elf exited with status $rc under qemu $machine"
fi
rc=0
"$host_runner" >"$host_out" || rc=$?
((rc == 0)) || die "host runner exited with status $rc"

summary=$(tail -n 1 "$host_out")
[[ "$summary" =~ ^ticks:\ ([0-9]+)\ joints:\ ([0-9]+)$ ]] || die "host output does not end with 'ticks: N joints: M'"
ticks=${BASH_REMATCH[1]} joints=${BASH_REMATCH[2]}

compare() { # compare REFERENCE OTHER LABEL
  local ref=$1 other=$2 label=$3
  if cmp -s "$ref" "$other"; then return 0; fi
  local msg line
  msg=$(cmp "$ref" "$other" 2>&1 || true)
  line=$(sed -n 's/.*line \([0-9][0-9]*\).*/\1/p' <<<"$msg" | head -n 1)
  echo "$msg" >&2
  if [[ -n "$line" ]]; then
    echo "first differing line $line:" >&2
    printf '  %-10s %s\n' "host:" "$(sed -n "${line}p" "$ref")" "$label:" "$(sed -n "${line}p" "$other")" >&2
  fi
  die "$label output differs from the host output ($ref vs $other)"
}
compare "$host_out" "$target_out" "$cpu"
echo "bit-exact: $cpu (qemu $machine) output == host output ($(wc -l <"$host_out") lines, $(wc -c <"$host_out") bytes;" \
     "$ticks ticks x $joints joints)"

# --- 4. instruction count (m4) ----------------------------------------------------------------------------
if [[ "$cpu" == m4 ]]; then
  addr() { arm-none-eabi-nm "$elf" | awk -v s="$1" '$3 == s {print $1}'; }
  start=$(addr __dmc_fw_tick_text_start) end=$(addr __dmc_fw_tick_text_end) tick=$(addr dmc_fw_tick)
  [[ -n "$start" && -n "$end" && -n "$tick" ]] || die "cannot read the __dmc_fw_tick_text_* / dmc_fw_tick addresses"
  ((0x$start < 0x$end)) || die "the tick text range [0x$start, 0x$end) is empty"
  (((0x$tick & ~1) >= 0x$start && (0x$tick & ~1) < 0x$end)) || die "dmc_fw_tick (0x$tick) is outside the tick range"
  plugin_log=$workdir/plugin.log
  rm -f "$plugin_log"
  counted_out=$workdir/target_${cpu}_plugin.txt
  rc=0
  run_qemu "$counted_out" "$workdir/qemu_plugin.log" -plugin "$plugin,start=0x$start,end=0x$end" -d plugin \
    -D "$plugin_log" || rc=$?
  if ((rc != 0)); then
    cat "$workdir/qemu_plugin.log" >&2
    die "the instrumented qemu run failed with status $rc"
  fi
  compare "$host_out" "$counted_out" "$cpu+plugin"
  in_range=$(awk '$1 == "insns_in_range:" {print $2}' "$plugin_log")
  total=$(awk '$1 == "insns_total:" {print $2}' "$plugin_log")
  [[ -n "$in_range" && -n "$total" ]] || { cat "$plugin_log" >&2; die "no counts from the plugin in $plugin_log"; }
  ((in_range > 0)) || die "the plugin counted no instruction in the tick range"
  echo "tick text range: [0x$start, 0x$end) ($((0x$end - 0x$start)) bytes)"
  echo "insns_in_range: $in_range"
  echo "insns_total: $total"
  awk -v n="$in_range" -v t="$ticks" -v j="$joints" \
    'BEGIN {printf "insn_per_joint_tick_scenario: %.1f (mixed modes and faults, tick code only)\n", n / (t * j)}'
  # The figure that matters for a board's budget: the worst steady mode, with the whole controller counted
  # (tick, command validation, frame decoding and CRC; the runner even encodes its frames on the target).
  # Friction compensation on (current_torque_fc) is a steady mode like the others.
  worst=0 worst_mode="" modes_json=""
  for m in $steady_modes; do
    elf=$build/steady_$m.elf
    [[ -f "$elf" ]] || die "no $elf after the build"
    s_start=$(addr __dmc_fw_text_start) s_end=$(addr __dmc_fw_text_end)
    [[ -n "$s_start" && -n "$s_end" ]] || die "cannot read the __dmc_fw_text_* addresses of $elf"
    plugin_log=$workdir/plugin_$m.log
    rm -f "$plugin_log" "$workdir/pcs_$m.txt"
    rc=0
    run_qemu "$workdir/steady_$m.txt" "$workdir/qemu_steady_$m.log" \
      -plugin "$plugin,start=0x$s_start,end=0x$s_end,pcs=$workdir/pcs_$m.txt" -d plugin -D "$plugin_log" || rc=$?
    ((rc == 0)) || { cat "$workdir/qemu_steady_$m.log" >&2; die "steady run '$m' failed with status $rc"; }
    grep -q '^steady ok$' "$workdir/steady_$m.txt" || die "steady run '$m' left its mode or faulted"
    n=$(awk '$1 == "insns_in_range:" {print $2}' "$plugin_log")
    t=$(sed -n 's/^ticks: \([0-9]*\) joints: 1$/\1/p' "$workdir/steady_$m.txt")
    [[ -n "$n" && -n "$t" ]] || die "no count for steady run '$m'"
    per=$(awk -v n="$n" -v t="$t" 'BEGIN {printf "%.1f", n / t}')
    echo "steady $m: $per insn per tick (controller incl. 500 Hz frame handling)"
    modes_json+="${modes_json:+, }\"$m\": $per"
    if awk -v a="$worst" -v b="$per" 'BEGIN {exit !(b > a)}'; then worst=$per worst_mode=$m worst_ticks=$t; fi
  done
  echo "insn_per_joint_tick: $worst ($worst_mode)"
  # Where the worst mode's instructions go, per stage (inlined static functions, through addr2line).
  elf=$build/steady_$worst_mode.elf
  python3 "$here/insn_profile.py" arm-none-eabi-addr2line "$elf" "$workdir/pcs_$worst_mode.txt" "$worst_ticks" \
    --json "$workdir/profile.json" || die "the instruction profile of '$worst_mode' failed"
  read -r state_bytes config_bytes < <(sed -n 's/^sizes: state \([0-9]*\) config \([0-9]*\)$/\1 \2/p' \
    "$workdir/steady_$worst_mode.txt")
  [[ -n "$state_bytes" && -n "$config_bytes" ]] || die "steady run '$worst_mode' printed no struct sizes"
  tick_stack=$(find "$build/CMakeFiles/dmc_fw_controller.dir" -name 'joint_controller.c.su' -exec \
    awk -F'\t' '$1 ~ /:dmc_fw_tick$/ {print $2}' {} +)
  [[ -n "$tick_stack" ]] || die "no stack usage of dmc_fw_tick in the .su files"
  echo "sizes (target): dmc_fw_state $state_bytes B, dmc_fw_config $config_bytes B, dmc_fw_tick stack $tick_stack B"
  cat >"$workdir/fw_cost.json" <<JSON
{"insn_per_joint_tick": {$modes_json}, "insn_worst_steady": $worst, "insn_worst_steady_mode": "$worst_mode",
 "insn_budget": $insn_budget, "insn_scenario_avg": $(awk -v n="$in_range" -v t="$ticks" -v j="$joints" 'BEGIN {printf "%.1f", n / (t * j)}'),
 "flash_bytes": $flash, "flash_budget": $flash_budget, "static_ram_bytes": $ram,
 "state_bytes": $state_bytes, "config_bytes": $config_bytes, "ram_budget_per_joint": $ram_budget,
 "tick_stack_bytes": $tick_stack, "bit_exact": true, "bit_exact_lines": $(wc -l <"$host_out"),
 "profile": $(cat "$workdir/profile.json")}
JSON
  echo "firmware cost written to $workdir/fw_cost.json"
  # The budgets, checked here so that a drift fails the build's tests, not only a later summary.
  awk -v w="$worst" -v b="$insn_budget" 'BEGIN {exit !(w <= b)}' ||
    die "worst steady mode '$worst_mode' takes $worst instructions per joint tick, over the budget of $insn_budget"
  ((state_bytes <= ram_budget)) || die "dmc_fw_state is $state_bytes bytes, over the $ram_budget-byte budget per joint"
  ((config_bytes <= ram_budget)) || die "dmc_fw_config is $config_bytes bytes, over the $ram_budget-byte budget"
fi
echo "check_target: $cpu OK"

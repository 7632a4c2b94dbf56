#!/usr/bin/env bash
# planner.sh DMC_PLAN DMC_COSIM SOURCE_DIR WORK_DIR: dmc-plan on its test problem (tests/data/planning_tiny.yaml).
#  - one thread, two threads and `mpirun -np 2` give byte-identical journals and plans;
#  - a search killed (SIGKILL) mid-way and resumed gives the uninterrupted journal and plan;
#  - dmc-cosim runs the planner's plan file to the planner's own verification figures;
#  - a planning-file typo, an occupied folder, a search without one valid evaluation and a changed planning
#    file are errors that say so.
set -euo pipefail
plan=$1; cosim=$2; src=$3; work=$4
rm -rf "$work"; mkdir -p "$work"
P=$src/tests/data/planning_tiny.yaml
fail() { echo "planner.sh: $*"; exit 1; }
same() {  # same DIR_A DIR_B: the searches agree byte for byte
  for f in journal.txt plan.csv motion.yaml convergence.csv; do
    cmp -s "$1/$f" "$2/$f" || fail "$1/$f and $2/$f differ"
  done
}

"$plan" "$P" --out "$work/w1" --workers 1 > "$work/w1.log" 2>&1 || { cat "$work/w1.log"; fail "the one-thread search failed"; }
"$plan" "$P" --out "$work/w2" --workers 2 > "$work/w2.log" 2>&1 || { cat "$work/w2.log"; fail "the two-thread search failed"; }
same "$work/w1" "$work/w2"
grep -q '"evaluations": 16' "$work/w1/best.json" || fail "the search did not use its 16 evaluations"

# MPI: two ranks, one thread each. Open MPI's own allocations outlive MPI_Finalize (no leak check there).
mpiargs=(-np 2 --oversubscribe)
[ "$(id -u)" = 0 ] && mpiargs+=(--allow-run-as-root)
ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" mpirun "${mpiargs[@]}" "$plan" "$P" --out "$work/mpi" > "$work/mpi.log" 2>&1 \
  || { cat "$work/mpi.log"; fail "the MPI search failed"; }
grep -q '"processes": 2' "$work/mpi/best.json" || fail "the MPI search did not run on two processes"
same "$work/w1" "$work/mpi"

# Kill a two-thread search (batches of 2: speculative points in its journal) once it holds 5
# evaluations, resume it on one thread.
"$plan" "$P" --out "$work/killed" --workers 2 > "$work/killed.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ -f "$work/killed/journal.txt" ] && [ "$(wc -l < "$work/killed/journal.txt")" -ge 6 ] && break
  sleep 0.1
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
[ -f "$work/killed/best.json" ] && fail "the search finished before it was killed (the test proves nothing)"
n=$(($(wc -l < "$work/killed/journal.txt") - 1))
[ "$n" -lt 16 ] || fail "the search had finished its evaluations when it was killed"
"$plan" --resume "$work/killed" --workers 1 > "$work/resumed.log" 2>&1 || { cat "$work/resumed.log"; fail "the resumed search failed"; }
grep -qE "resuming after $n\$" "$work/resumed.log" || { cat "$work/resumed.log"; fail "the resume did not start from the $n journaled evaluations"; }
same "$work/w1" "$work/killed"

# dmc-cosim executes the plan file: the same run as the planner's verification.
dur=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['plan']['duration_s'])" "$work/w1/verify/summary.json")
"$cosim" "$src/scenarios/sitting_sideways.yaml" --set "plan={file: $work/w1/plan.csv}" --duration "$dur" --out "$work/cosim" \
  > "$work/cosim.log" 2>&1 || { cat "$work/cosim.log"; fail "dmc-cosim could not run the plan file"; }
python3 - "$work/w1/verify/summary.json" "$work/cosim/summary.json" <<'EOF' || fail "dmc-cosim's run of the plan differs from the planner's verification"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for k in ("achieved_root_dy_m", "achieved_root_dx_m", "planned_root_dy_m"):
    if a["plan"][k] != b["plan"][k]:
        sys.exit(f"{k}: planner {a['plan'][k]} vs dmc-cosim {b['plan'][k]}")
EOF

# --no-verify: the search's files without the full run; --rank-check: short and full fitness of N candidates.
"$plan" "$P" --out "$work/nv" --workers 2 --no-verify > "$work/nv.log" 2>&1 || { cat "$work/nv.log"; fail "--no-verify failed"; }
cmp -s "$work/w1/journal.txt" "$work/nv/journal.txt" || fail "--no-verify searched differently"
[ ! -e "$work/nv/plan.csv" ] && ! grep -q verification "$work/nv/best.json" || fail "--no-verify still verified"
"$plan" "$P" --out "$work/rank" --workers 2 --rank-check 3 > "$work/rank.log" 2>&1 || { cat "$work/rank.log"; fail "--rank-check failed"; }
[ "$(wc -l < "$work/rank/rank_check.csv")" = 4 ] || fail "--rank-check 3 did not run 3 candidates"
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['candidates'] == 3, d" "$work/rank/rank_check.json" \
  || fail "rank_check.json is not valid"

# Errors.
out=$("$plan" "$P" --out "$work/w1" 2>&1) && fail "an occupied folder was searched again"
grep -q "holds a search already" <<< "$out" || fail "no message for an occupied folder: $out"
sed -e "s|^scenario: .*|scenario: $src/scenarios/sitting_sideways.yaml|" -e "s|^motion: .*|motion: $src/tests/data/motion_tiny.yaml|" \
    -e 's/  seed: 3/  seeed: 3/' "$P" > "$work/planning_typo.yaml"
out=$("$plan" "$work/planning_typo.yaml" --out "$work/typo" 2>&1) && fail "a typo was accepted"
grep -q "planning_typo.yaml: search.*seeed" <<< "$out" || fail "the typo's message does not name the file and key: $out"
out=$("$plan" "$P" --out "$work/invalid" --workers 1 --no-verify --set 'variables.0.keys={cycle.0.tau.NOPE: 1}' 2>&1) \
  && fail "a search without one valid evaluation exited 0: $out"
grep -q "none of the 16 evaluations was valid" <<< "$out" || fail "no message for a search without a valid evaluation: $out"
cp -r "$work/w1" "$work/changed"
echo "# edited" >> "$work/changed/planning.yaml"
out=$("$plan" --resume "$work/changed" 2>&1) && fail "a changed planning file was resumed"
grep -q "changed since the search" <<< "$out" || fail "no message for a changed planning file: $out"
echo "planner OK"

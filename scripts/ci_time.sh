#!/usr/bin/env bash
# Measures CI as CI runs it: a clean clone of the committed HEAD in a scratch folder (with ../shared beside
# it when this checkout has one), `bash .ci/run` there, its wall time into results/ci_wall_s.json; then the
# summary, the committed snapshot and the README's tables are refreshed with it (as scripts/main.sh does).
# About 30 minutes on 2 cores. Exits with CI's status.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
git clone -q "$repo" "$scratch/main"
[ -d ../shared ] && ln -s "$(cd ../shared && pwd)" "$scratch/shared"
start=$(date +%s)
rc=0
(cd "$scratch/main" && CI=true bash .ci/run </dev/null) >"$scratch/ci.log" 2>&1 || rc=$?
wall=$(($(date +%s) - start))
tail -n 15 "$scratch/ci.log"
if ((rc != 0)); then
  echo "ci_time: .ci/run failed with status $rc after $wall s" >&2
  exit "$rc"
fi
mkdir -p results
echo "{\"ci_wall_s\": $wall}" >results/ci_wall_s.json
echo "ci_time: clean-clone .ci/run passed in $wall s"
py=/usr/bin/python3
"$py" tools/experiments/summarize.py results >/dev/null
cp results/summary.json docs/measured/summary.json
"$py" tools/experiments/readme.py docs/measured/summary.json README.md

#!/usr/bin/env bash
# bench/report.py on a plain sphereflake_bench JSON (not one of its own runs): the report says
# what the run repeated and on how many threads, with no "?"; a JSON that is not a bench run
# is refused with a one-line reason. Nothing is written outside the scratch folder.
#   report_plain_json.sh SOURCE_DIR SPHEREFLAKE_BENCH
set -euo pipefail
src=$1 bench=$2
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
"$bench" --image=32 --benchmark_filter='BM_Trace/skiparray/level:3/rays:random/workers:1/' \
    --benchmark_repetitions=2 --benchmark_min_time=0.01 \
    --benchmark_out="$scratch/plain.json" --benchmark_out_format=json >/dev/null
/usr/bin/python3 "$src/bench/report.py" --json "$scratch/plain.json" --out-dir "$scratch/r"
report=$scratch/r/performance.md
grep -q 'Repetitions: Trace rows 2\.' "$report"
grep -q '^## Mrays/s, 1 worker thread$' "$report"
grep -q 'Load average (1, 5, 15 min) when the run started: [0-9]' "$report"
if grep -n '?' "$report" "$scratch/r/summary.md"; then echo "an unknown in the report"; exit 1; fi
echo '{"rows": []}' >"$scratch/other.json"
if /usr/bin/python3 "$src/bench/report.py" --json "$scratch/other.json" --out-dir "$scratch/r2" \
    2>"$scratch/err"; then
    echo "a JSON without benchmarks was accepted"; exit 1
fi
grep -q "is not a sphereflake_bench JSON" "$scratch/err"
echo "plain JSON reported; other JSON refused"

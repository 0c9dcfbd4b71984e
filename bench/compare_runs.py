#!/usr/bin/python3
"""Compares two runs of the suite (two commits, two machines) with Google Benchmark's own
compare.py, after checking that they timed the same work.

  /usr/bin/python3 bench/compare_runs.py OLD.json NEW.json [compare.py options]

OLD.json and NEW.json are bench/report.py or sphereflake_bench --benchmark_out JSONs. It
refuses (exit 2) a pair whose image side, ray counts, build type or thread count differ, which
compare.py itself would compare without a word, then hands both to
`compare.py benchmarks OLD NEW` (Debian: libbenchmark-tools, /usr/share/benchmark/compare.py;
its U test needs python3-scipy; both installed by .ci/bootstrap).
"""
import json
import os
import subprocess
import sys

COMPARE = "/usr/share/benchmark/compare.py"
MUST_MATCH = ("image_side", "rays_primary", "rays_random", "workers_all",
              "sphereflake_build_type")


def context(path):
    try:
        with open(path) as f:
            return json.load(f).get("context", {})
    except (OSError, ValueError) as e:
        sys.exit(f"compare_runs.py: cannot read '{path}': {e}")


def main():
    if len(sys.argv) < 3:
        sys.exit("usage: bench/compare_runs.py OLD.json NEW.json [compare.py options]")
    old, new, rest = sys.argv[1], sys.argv[2], sys.argv[3:]
    a, b = context(old), context(new)
    differ = [f"{k} {a.get(k)} vs {b.get(k)}" for k in MUST_MATCH if a.get(k) != b.get(k)]
    if differ:
        print(f"compare_runs.py: the runs timed different work: {'; '.join(differ)}",
              file=sys.stderr)
        sys.exit(2)
    if not os.path.exists(COMPARE):
        sys.exit(f"compare_runs.py: {COMPARE} is missing: apt-get install libbenchmark-tools")
    for label, c, path in (("old", a, old), ("new", b, new)):
        print(f"{label}: {path}: commit {c.get('sphereflake_commit', '?')}, "
              f"{c.get('host_name', '?')}, {c.get('date', '?')}, load {c.get('load_avg')}")
    sys.exit(subprocess.run([sys.executable, COMPARE] + rest + ["benchmarks", old, new])
             .returncode)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Median timings of whole `sphereflake render` runs, as a Markdown table.

Each configuration runs --runs times, interleaved (every backend once per round), so that
the noise of a shared machine falls on all backends alike. Peak memory is the maximum
resident set size that /usr/bin/time -v reports for the whole process.

  bench/render_medians.py --levels 6 8 9 --backends skiparray-2005 skiparray --threads 1 2
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_BINARY = os.path.join(HERE, "..", "build", "bin", "sphereflake")


def run_once(binary, backend, level, size, spp, threads, workdir):
    stats = os.path.join(workdir, "stats.json")
    image = os.path.join(workdir, "flake.png")
    command = ["/usr/bin/time", "-v", binary, "render", "--level", str(level), "--size",
               str(size), "--spp", str(spp), "--backend", backend, "--threads", str(threads),
               "-o", image, "--stats", stats, "--quiet"]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit(f"failed: {' '.join(command)}\n{result.stderr}")
    peak_kib = next(int(line.split(":")[1]) for line in result.stderr.splitlines()
                    if "Maximum resident set size" in line)
    with open(stats) as f:
        record = json.load(f)
    record["peak_bytes"] = peak_kib * 1024
    return record


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=DEFAULT_BINARY)
    parser.add_argument("--levels", type=int, nargs="+", default=[6, 8])
    parser.add_argument("--backends", nargs="+", default=["skiparray-2005", "skiparray"])
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--spp", type=int, default=4)
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()

    print(f"| backend | level | threads | build s | render s | Mrays/s | bytes/sphere "
          f"| peak MiB |  ({args.size}^2, {args.spp} spp, median of {args.runs} runs)")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as workdir:
        for level in args.levels:
            for threads in args.threads:
                runs = {b: [] for b in args.backends}
                for _ in range(args.runs):
                    for backend in args.backends:
                        runs[backend].append(run_once(args.binary, backend, level, args.size,
                                                      args.spp, threads, workdir))
                for backend in args.backends:
                    r = runs[backend]
                    med = lambda key: statistics.median(x[key] for x in r)
                    print(f"| {backend} | {level} | {threads} | {med('build_seconds'):.3f} "
                          f"| {med('render_seconds'):.3f} | {med('mrays_per_second'):.2f} "
                          f"| {r[0]['bytes_per_sphere']:.0f} | {med('peak_bytes') / 2**20:.0f} |",
                          flush=True)


if __name__ == "__main__":
    main()

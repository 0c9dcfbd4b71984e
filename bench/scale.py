#!/usr/bin/env python3
"""How build time, peak memory and render time grow with the flake, backend by backend.

Renders the default view (1024^2, 4 spp, 2 threads) with each backend at every level from
--first up to the deepest it holds (its registry limit, and at most --last), interleaved
round by round, and writes the medians as JSON, a Markdown table and a log-log plot
against the sphere count. Peak memory is the whole process's maximum resident set
(/usr/bin/time -v), so it includes the picture and the program (about 150 MiB).

  /usr/bin/python3 bench/scale.py --json bench/scale.json --plot docs/scale.png
  /usr/bin/python3 bench/scale.py --from-json bench/scale.json --plot docs/scale.png  # replot
  /usr/bin/python3 bench/scale.py --check    # docs/scale.md's table is bench/scale.json's

Levels that take long get fewer runs: --runs for levels up to 8, one run from level 9 on
for backends whose build takes more than 10 s (Embree's, the generic BVHs).
"""
import argparse
import json
import os
import statistics
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_medians import DEFAULT_BINARY, run_once  # noqa: E402

# The deepest level each backend holds on this machine (24 GiB): the stored layouts are
# limited by memory (the render command's guard refuses what does not fit), the procedural
# one by float precision (docs/layouts.md, "Float separation limit").
DEEPEST = {
    "flake-wide": 10,
    "skiparray": 10,
    "flake-procedural": 15,
    "embree-user": 9,
    "embree-spheres": 9,
    "bvh8": 9,
}
SLOW_BUILDS = {"embree-user", "embree-spheres", "bvh8"}


def sphere_count(level):
    return (9 ** level - 1) // 8


def runs_for(backend, level, runs):
    if level >= 9 and backend in SLOW_BUILDS:
        return 1
    if level >= 10:
        return min(runs, 2)
    return runs


def measure(args):
    results = {}
    with tempfile.TemporaryDirectory() as workdir:
        for level in range(args.first, args.last + 1):
            backends = [b for b in args.backends if DEEPEST[b] >= level]
            for round_ in range(max(runs_for(b, level, args.runs) for b in backends)):
                for backend in backends:
                    if round_ >= runs_for(backend, level, args.runs):
                        continue
                    record = run_once(args.binary, backend, level, 1024, 4, 2, workdir)
                    results.setdefault(backend, {}).setdefault(level, []).append(record)
                    print(f"{backend} level {level}: build {record['build_seconds']:.3f} s, "
                          f"render {record['render_seconds']:.3f} s, "
                          f"peak {record['peak_bytes'] / 2**20:.0f} MiB", file=sys.stderr,
                          flush=True)
    table = []
    for backend, levels in results.items():
        for level, runs in sorted(levels.items()):
            med = lambda key: statistics.median(r[key] for r in runs)  # noqa: E731
            table.append({"backend": backend, "level": level, "spheres": sphere_count(level),
                          "runs": len(runs), "build_seconds": med("build_seconds"),
                          "render_seconds": med("render_seconds"),
                          "peak_bytes": med("peak_bytes"),
                          "build_seconds_all": [r["build_seconds"] for r in runs]})
    return table


def markdown(table):
    lines = ["| backend | level | spheres | runs | build s (median; all) | peak MiB | render s |",
             "|---|---|---|---|---|---|---|"]
    for row in table:
        every = ", ".join(f"{b:.2f}" for b in row["build_seconds_all"])
        lines.append(f"| `{row['backend']}` | {row['level']} | {row['spheres']:,} | {row['runs']} "
                     f"| {row['build_seconds']:.3f} ({every}) | {row['peak_bytes'] / 2**20:.0f} "
                     f"| {row['render_seconds']:.3f} |")
    return "\n".join(lines)


def plot(table, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from matplotlib.ticker import FuncFormatter, LogLocator

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    panels = [("build_seconds", "build s", 1), ("peak_bytes", "peak memory, MiB", 2**20),
              ("render_seconds", "render s (1024², 4 spp, 2 threads)", 1)]
    # Plain numbers at 1, 2 and 5 of every decade: a log axis spanning less than a decade
    # (memory, render seconds) otherwise shows one label or none.
    plain = FuncFormatter(lambda v, _: f"{v:,.0f}" if v >= 10 else f"{v:g}")
    for ax, (key, label, unit) in zip(axes, panels):
        for backend in dict.fromkeys(r["backend"] for r in table):
            rows = [r for r in table if r["backend"] == backend and r[key] > 0]
            ax.plot([r["spheres"] for r in rows], [r[key] / unit for r in rows], marker="o",
                    label=backend)
        ax.set_xscale("log")
        ax.set_yscale("log")
        if key != "build_seconds":
            ax.yaxis.set_major_locator(LogLocator(subs=(1, 2, 5)))
            ax.yaxis.set_major_formatter(plain)
            ax.yaxis.set_minor_formatter(FuncFormatter(lambda *_: ""))
        ax.set_xlabel("spheres")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    temporary = path + ".tmp.png"
    fig.savefig(temporary, dpi=110)
    os.replace(temporary, path)


HERE = os.path.dirname(os.path.abspath(__file__))


def check():
    """docs/scale.md's table against bench/scale.json, the run it reports."""
    with open(os.path.join(HERE, "scale.json")) as f:
        table = markdown(json.load(f))
    with open(os.path.join(HERE, "..", "docs", "scale.md")) as f:
        doc = f.read()
    if table not in doc:
        sys.exit("scale.py --check: docs/scale.md's table is not what bench/scale.json gives; "
                 "rewrite it from `bench/scale.py --from-json bench/scale.json`")
    print("scale.py --check: docs/scale.md's table is bench/scale.json's")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--binary", default=DEFAULT_BINARY)
    parser.add_argument("--backends", nargs="+", default=list(DEEPEST))
    parser.add_argument("--first", type=int, default=6)
    parser.add_argument("--last", type=int, default=15)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--json", help="write the medians here")
    parser.add_argument("--plot", help="write the log-log plot here (PNG)")
    parser.add_argument("--from-json", help="take the medians from this saved JSON instead of "
                        "running")
    parser.add_argument("--check", action="store_true", help="exit 1 unless docs/scale.md's "
                        "table is what bench/scale.json gives")
    args = parser.parse_args()
    if args.check:
        return check()
    unknown = [b for b in args.backends if b not in DEEPEST]
    if unknown:
        sys.exit(f"scale.py: no deepest level known for {', '.join(unknown)}; "
                 f"allowed: {', '.join(DEEPEST)}")
    if args.plot:
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            sys.exit("scale.py: --plot needs matplotlib (apt-get install python3-matplotlib)")
    if args.from_json:
        with open(args.from_json) as f:
            table = json.load(f)
    else:
        table = measure(args)
    print(markdown(table))
    if args.json:
        temporary = args.json + ".tmp"
        with open(temporary, "w") as f:
            json.dump(table, f, indent=1)
        os.replace(temporary, args.json)
    if args.plot:
        plot(table, args.plot)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Runs sphereflake_bench (or reads a saved JSON of it) and writes docs/performance.md with
its tables and plots.

  /usr/bin/python3 bench/report.py               # run the suite (about 10 minutes), then write
  /usr/bin/python3 bench/report.py --json F.json # write from a saved --benchmark_out JSON

It needs matplotlib (Debian: python3-matplotlib, which .ci/bootstrap installs for
/usr/bin/python3) and checks for it before it starts.
"""
import argparse
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BENCH = os.path.join(ROOT, "build", "bin", "sphereflake_bench")
DOCS = os.path.join(ROOT, "docs")
REFERENCE = "embree-spheres"  # what a user would pick instead: every ratio is against it
NAME = re.compile(r"BM_(?P<what>Build|Trace)/(?P<backend>[^/]+)/level:(?P<level>\d+)"
                  r"(?:/rays:(?P<rays>\w+))?(?:/threads:(?P<threads>\d+))?")


def command_output(command):
    try:
        return subprocess.run(command, capture_output=True, text=True).stdout.strip()
    except OSError:
        return "unknown"


def machine(context):
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {
        "cpu": cpu,
        "cores": context.get("num_cpus"),
        "compiler": command_output(["c++", "--version"]).splitlines()[0],
        "embree": command_output(["dpkg-query", "-W", "-f=${Version}", "libembree3-3"]),
        "date": context.get("date"),
    }


def parse(report):
    builds, traces = {}, {}
    for b in report["benchmarks"]:
        m = NAME.match(b["name"])
        if not m or b.get("error_occurred"):
            continue
        backend, level = m["backend"], int(m["level"])
        if m["what"] == "Build":
            seconds = b["real_time"] / {"ms": 1e3, "us": 1e6, "ns": 1e9, "s": 1}[b["time_unit"]]
            builds[(backend, level)] = (seconds, b["bytes_per_sphere"])
        else:
            traces[(backend, level, m["rays"], int(m["threads"]))] = b["rays_per_second"] / 1e6
    return builds, traces


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def require_matplotlib():
    """Fails before anything runs when the plots could not be drawn."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot  # noqa: F401
    except ImportError as e:
        sys.exit(f"report.py: {sys.executable} cannot import matplotlib ({e}); install it "
                 "(apt-get install python3-matplotlib, which .ci/bootstrap does, then run "
                 "/usr/bin/python3 bench/report.py; or pip install matplotlib)")


def replace_file(path, write):
    """Writes through `write(temporary path)`, then renames: a failed run leaves the old file."""
    temporary = f"{path}.tmp{os.getpid()}{os.path.splitext(path)[1]}"
    try:
        write(temporary)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def plots(builds, traces, backends, levels, threads):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    for ax, kind in zip(axes, ["primary", "shadow", "random"]):
        for b in backends:
            xs = [l for l in levels if (b, l, kind, threads) in traces]
            ax.plot(xs, [traces[(b, l, kind, threads)] for l in xs], marker="o", label=b)
        ax.set_yscale("log")
        ax.set_title(f"{kind} rays, {threads} threads")
        ax.set_xlabel("level")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("Mrays/s")
    axes[0].legend()
    fig.tight_layout()
    replace_file(os.path.join(DOCS, "performance_throughput.png"),
                 lambda path: fig.savefig(path, dpi=90))

    fig, ax = plt.subplots(figsize=(6, 4))
    for b in backends:
        xs = [l for l in levels if (b, l) in builds]
        ax.plot(xs, [builds[(b, l)][0] for l in xs], marker="o", label=b)
    ax.set_yscale("log")
    ax.set_xlabel("level")
    ax.set_ylabel("build seconds")
    ax.set_title("build time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    replace_file(os.path.join(DOCS, "performance_build.png"),
                 lambda path: fig.savefig(path, dpi=90))


def write(report, source):
    builds, traces = parse(report)
    backends = sorted({b for b, _ in builds} | {b for b, *_ in traces},
                      key=lambda b: (b != "skiparray", b))
    levels = sorted({l for _, l in builds} | {l for _, l, *_ in traces})
    threads = max(t for *_, t in traces)
    info = machine(report.get("context", {}))
    out = ["# Performance", "",
           f"Generated by `/usr/bin/python3 bench/report.py` from {source}. Machine: {info['cpu']}, "
           f"{info['cores']} cores; {info['compiler']}; Embree {info['embree']}; "
           f"run {info['date']}. Trace rates are rays per second on real time; primary rays "
           "are the default view (1024^2, 4 spp, unless --image changed it), shadow rays those of skiparray's lit hits, "
           "random rays as many seeded rays through the flake's ball. Every backend's answers "
           "were checked against skiparray's before it was timed. The machine is shared and "
           "noisy: compare backends by the ratios, which come from one run.", "",
           "![Throughput against level](performance_throughput.png)", "",
           "![Build time against level](performance_build.png)", ""]
    for t in sorted({t for *_, t in traces}, reverse=True):
        out += [f"## Mrays/s, {t} thread{'s' if t > 1 else ''}", ""]
        rows = []
        for l in levels:
            for b in backends:
                cells = [traces.get((b, l, k, t)) for k in ("primary", "shadow", "random")]
                if all(c is None for c in cells):
                    continue
                ref = [traces.get((REFERENCE, l, k, t)) for k in ("primary", "shadow", "random")]
                ratio = [f"{c / r:.2f}" if c and r else "" for c, r in zip(cells, ref)]
                rows.append([l, b] + [f"{c:.2f}" if c else "" for c in cells] + ratio)
        out += [table(["level", "backend", "primary", "shadow", "random",
                       f"primary / {REFERENCE}", f"shadow / {REFERENCE}",
                       f"random / {REFERENCE}"], rows), ""]
    out += ["## Build", ""]
    rows = []
    for l in levels:
        for b in backends:
            if (b, l) not in builds:
                continue
            s, bps = builds[(b, l)]
            r = builds.get((REFERENCE, l), (None,))[0]
            rows.append([l, b, f"{s:.4f}", f"{s / r:.2f}" if r else "", f"{bps:.1f}"])
    out += [table(["level", "backend", "build s", f"/ {REFERENCE}", "bytes per sphere"], rows),
            ""]
    plots(builds, traces, backends, levels, threads)

    def write_markdown(path):
        with open(path, "w") as f:
            f.write("\n".join(out))

    replace_file(os.path.join(DOCS, "performance.md"), write_markdown)
    print(f"wrote docs/performance.md and its plots ({len(builds)} builds, {len(traces)} traces)")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", help="a saved sphereflake_bench --benchmark_out JSON")
    parser.add_argument("--out", default=os.path.join(HERE, "results.json"),
                        help="where a new run saves its JSON")
    args = parser.parse_args()
    require_matplotlib()
    source = args.json
    if not source:
        if not os.path.exists(BENCH):
            sys.exit(f"report.py: {BENCH} is missing; build it first "
                 "(cmake --build build --target sphereflake_bench, or bash .ci/bootstrap test)")
        status = subprocess.run([BENCH, f"--benchmark_out={args.out}",
                                 "--benchmark_out_format=json"]).returncode
        if status != 0:
            sys.exit(f"report.py: sphereflake_bench failed (exit {status})")
        source = args.out
    with open(source) as f:
        report = json.load(f)
    write(report, f"`{os.path.relpath(source, ROOT)}`")


if __name__ == "__main__":
    main()

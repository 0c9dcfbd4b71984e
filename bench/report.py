#!/usr/bin/python3
"""Runs sphereflake_bench (or reads a saved JSON of it) and writes a report of its tables and
plots: performance.md, performance_throughput.png, performance_build.png, summary.md (the
README's table) and the run's JSON, into --out-dir (default build/report). Only
--update-docs writes docs/performance.md, its plots, README.md's summary, the figures
docs/layouts.md quotes (between its <!-- report.py: NAME --> markers) and bench/results.json,
the files the repository keeps; --check says whether they are what that JSON gives.

  /usr/bin/python3 bench/report.py                       # run levels 3-9, report to build/report
  /usr/bin/python3 bench/report.py --levels 6 8 9        # only these levels
  /usr/bin/python3 bench/report.py --filter 'BM_Trace/skiparray/level:3/' --image 64
                                                         # one process with this filter
  /usr/bin/python3 bench/report.py --json F.json         # from a saved JSON (of this script
                                                         # or of sphereflake_bench)
  /usr/bin/python3 bench/report.py --update-docs         # the reference run, into docs/

A run is one sphereflake_bench process per level and scene (2005, balls), with Google
Benchmark's random interleaving of its repetitions (all of a level's structures are held at
once; every level, or both scenes of level 9, would not fit in memory), merged into one JSON. Everything the
report says about the machine and the build comes from that JSON, never from the machine
running this script.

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
DEFAULT_OUT_DIR = os.path.join(ROOT, "build", "report")
EMBREE = ("embree-user", "embree-spheres")  # ratios are against the faster of the two
KINDS = ("primary", "shadow", "random", "reflect", "lights")
NAME = re.compile(r"BM_(?P<what>Build|Trace|Render)/(?P<backend>[^/]+)/level:(?P<level>\d+)"
                  r"(?:/rays:(?P<rays>\w+))?(?:/scene:(?P<scene>\w+))?"
                  r"(?:/workers:(?P<workers>\d+))?")
UNIT = {"ms": 1e3, "us": 1e6, "ns": 1e9, "s": 1}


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


class Measure:
    """A median with the min-max spread of its repetitions (one repetition: all equal)."""

    def __init__(self, median, low, high, cv=None, reps=1):
        self.median, self.low, self.high, self.cv, self.reps = median, low, high, cv, reps

    def overlaps(self, other):
        return self.low <= other.high and other.low <= self.high

    def text(self, digits):
        if self.reps == 1:
            return f"{self.median:.{digits}f}"
        return f"{self.median:.{digits}f} ({self.low:.{digits}f}-{self.high:.{digits}f})"


def value(row, what):
    if what in ("Build", "Render"):
        return row["real_time"] / UNIT[row["time_unit"]]
    return row["rays_per_second"] / 1e6


def parse(report):
    """(builds, traces, counters): Measures by (backend, level[, kind, workers])."""
    rows = {}
    for row in report["benchmarks"]:
        m = NAME.match(row["name"])
        if not m or row.get("error_occurred"):
            continue
        key = (m["what"], m["backend"], int(m["level"]), m["rays"],
               int(m["workers"]) if m["workers"] else None)
        entry = rows.setdefault(key, {"runs": [], "aggregates": {}, "row": row})
        if row.get("run_type") == "aggregate":
            entry["aggregates"][row["aggregate_name"]] = row
        else:
            entry["runs"].append(row)
    builds, traces, extra, renders = {}, {}, {}, {}
    for (what, backend, level, kind, workers), entry in rows.items():
        agg, runs = entry["aggregates"], entry["runs"]
        if {"median", "min", "max"} <= agg.keys():
            measure = Measure(value(agg["median"], what), value(agg["min"], what),
                              value(agg["max"], what),
                              agg["cv"]["real_time"] if "cv" in agg else None, len(runs))
        elif runs:
            values = sorted(value(r, what) for r in runs)
            measure = Measure(values[len(values) // 2], values[0], values[-1], None,
                              len(values))
        else:
            continue
        if what == "Build":
            builds[(backend, level)] = (measure, entry["row"].get("bytes_per_sphere"))
        elif what == "Render":
            renders[(backend, level, workers)] = measure
        else:
            traces[(backend, level, kind, workers)] = measure
            extra[(backend, level, kind, workers)] = entry["row"]
    return builds, traces, extra, renders


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def faster_embree(measures, key):
    """The Embree backend's Measure with the larger median rate at `key` (a function of
    the backend name), or None."""
    found = [measures[key(b)] for b in EMBREE if key(b) in measures]
    return max(found, key=lambda m: m.median) if found else None


def ratio_text(mine, theirs, higher_is_better=True):
    if not mine or not theirs:
        return ""
    r = mine.median / theirs.median if higher_is_better else theirs.median / mine.median
    noise = " (within noise)" if mine is not theirs and mine.reps > 1 and theirs.reps > 1 and \
        mine.overlaps(theirs) else ""
    return f"{r:.2f}{noise}"


def plots(builds, traces, backends, levels, workers, out_dir):
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(KINDS), figsize=(4.4 * len(KINDS), 4), sharey=True)
    for ax, kind in zip(axes, KINDS):
        drawn = sorted({l for b in backends for l in levels if (b, l, kind, workers) in traces})
        for b in backends:
            xs = [l for l in levels if (b, l, kind, workers) in traces]
            ms = [traces[(b, l, kind, workers)] for l in xs]
            if not xs:
                continue
            ax.errorbar(xs, [m.median for m in ms],
                        yerr=[[m.median - m.low for m in ms], [m.high - m.median for m in ms]],
                        marker="o", capsize=3, label=b)
        ax.set_yscale("log")
        ax.set_title(f"{kind} rays, {plural(workers, 'worker thread')}")
        ax.set_xlabel("level")
        ax.set_xticks(drawn)  # levels are whole numbers: no 6.5
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("Mrays/s (median, min-max)")
    # One legend for every panel, below them, clear of the data.
    legend = {}
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            legend.setdefault(label, handle)
    if legend:
        fig.legend(legend.values(), legend.keys(), loc="lower center",
                   ncol=min(len(legend), 9), fontsize=8)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    replace_file(os.path.join(out_dir, "performance_throughput.png"),
                 lambda path: fig.savefig(path, dpi=90))

    fig, ax = plt.subplots(figsize=(6, 4))
    for b in backends:
        xs = [l for l in levels if (b, l) in builds]
        if xs:
            ax.plot(xs, [builds[(b, l)][0].median for l in xs], marker="o", label=b)
    ax.set_yscale("log")
    ax.set_xlabel("level")
    ax.set_xticks(levels)
    ax.set_ylabel("build seconds (median)")
    ax.set_title("build time")
    ax.grid(True, which="both", alpha=0.3)
    if ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))  # beside the axes
    fig.tight_layout()
    replace_file(os.path.join(out_dir, "performance_build.png"),
                 lambda path: fig.savefig(path, dpi=90))


def shown_path(path):
    """`path` relative to the repository when it lies inside it, else absolute."""
    inside = os.path.relpath(os.path.abspath(path), ROOT)
    return os.path.abspath(path) if inside.startswith("..") else inside


def plural(n, word):
    return f"{n} {word}{'' if n == 1 else 's'}"


def repetitions_text(report):
    """What each kind of row repeated, from the rows themselves (a plain sphereflake_bench
    JSON has no summary of it)."""
    seen = {}
    for row in report["benchmarks"]:
        m = NAME.match(row["name"])
        if m and row.get("run_type") != "aggregate":
            seen.setdefault(m["what"], set()).add(int(row.get("repetitions", 1)))
    return "; ".join(f"{what} rows {', '.join(str(r) for r in sorted(reps))}"
                     for what, reps in sorted(seen.items())) or "none"


def describe_run(report, source, command):
    c = report.get("context", {})
    by_level = c.get("sphereflake_load_avg_by_level")
    if by_level:
        load_text = "when each level's run started: " + "; ".join(
            f"level {l}: " + " ".join(f"{x:.2f}" for x in v) for l, v in by_level.items() if v)
    else:
        load_text = "when the run started: " + " ".join(
            f"{x:.2f}" for x in c.get("load_avg", [])) if c.get("load_avg") else "not recorded"
    lines = [
        f"Generated by `/usr/bin/python3 bench/report.py{command}` from {source}, a run of "
        "commit "
        f"`{c.get('sphereflake_commit', 'unknown')}` ({c.get('sphereflake_build_type', '?')} "
        f"build, {c.get('sphereflake_compiler', '?')}, Embree {c.get('embree_version', '?')}) "
        f"on `{c.get('host_name', '?')}`{cpu_model_text(c)}, {c.get('num_cpus', '?')} CPUs at "
        f"{c.get('mhz_per_cpu', '?')} MHz, started {c.get('date', '?')}.",
        "",
        f"- Rays: primary = the default view at {c.get('image_side', '?')}^2 with 4 samples "
        f"({int(c.get('rays_primary', 0)):,} rays); random = {int(c.get('rays_random', 0)):,} "
        "seeded rays from a ball of radius 3 through the flake's ball; shadow = the shadow rays "
        "of skiparray's lit primary hits (their count per level is in the table of work per "
        "ray); reflect and lights = every reflection ray and every shadow ray toward the three "
        "lights of one render of the balls scene at the same side (levels 6, 8, 9 only). "
        "Every backend's answers were checked against skiparray's before it was timed.",
        f"- Load average (1, 5, 15 min) {load_text}. The "
        "machine is shared and noisy; every figure is the median of its repetitions with "
        "their min-max in brackets, and a ratio whose two min-max ranges overlap is marked "
        "within noise.",
        f"- Repetitions: {repetitions_text(report)}.",
    ]
    if c.get("library_build_type") == "debug":
        lines.append("- Google Benchmark reports its library as a debug build (Debian 12's "
                     "package): that concerns its own bookkeeping between iterations, which "
                     "the timed loops do not include; the project's code is a "
                     f"{c.get('sphereflake_build_type', '?')} build.")
    isas = {k[len("isa:"):]: v for k, v in c.items() if k.startswith("isa:")}
    if isas:
        lines.append("- Instruction set each backend ran: " +
                     ", ".join(f"{k} {v}" for k, v in sorted(isas.items())) + ".")
    return lines


def report_text(report, source, command):
    """The report's markdown lines and the README's summary, and what the plots need."""
    builds, traces, extra, renders = parse(report)
    if not builds and not traces and not renders:
        sys.exit("report.py: the JSON holds no sphereflake benchmark rows")
    backends = sorted({b for b, _ in builds} | {b for b, *_ in traces},
                      key=lambda b: (b.startswith("embree"), b))
    levels = sorted({l for _, l in builds} | {l for _, l, *_ in traces})
    all_workers = sorted({w for *_, w in traces}, reverse=True)
    out = ["# Performance", ""] + describe_run(report, source, command) + [
        "", "![Throughput against level](performance_throughput.png)", "",
        "![Build time against level](performance_build.png)", ""]
    for w in all_workers:
        out += [f"## Mrays/s, {plural(w, 'worker thread')}", "",
                "Ratios are to the faster of embree-user and embree-spheres at the same "
                "level, ray kind and thread count (above 1: faster than Embree).", ""]
        rows = []
        for l in levels:
            for b in backends:
                cells = [traces.get((b, l, k, w)) for k in KINDS]
                if all(c is None for c in cells):
                    continue
                refs = [faster_embree(traces, lambda e: (e, l, k, w)) for k in KINDS]
                rows.append([l, b] + [c.text(2) if c else "" for c in cells] +
                            [ratio_text(c, r) for c, r in zip(cells, refs)])
        out += [table(["level", "backend"] + list(KINDS) +
                      [f"{k} / faster Embree" for k in KINDS], rows), ""]
    out += ["## Work per ray", "",
            "Rays per set, and for the backends that count their walk (an untimed counting "
            "instantiation), nodes visited and sphere tests per ray "
            f"({all_workers[-1] if all_workers else 1} worker row; counts do not depend on "
            "threads).", ""]
    rows = []
    w = all_workers[-1] if all_workers else 1
    for l in levels:
        for b in backends:
            for k in KINDS:
                row = extra.get((b, l, k, w))
                if not row:
                    continue
                counted = [row.get(c) for c in ("nodes_per_ray", "bound_tests_per_ray",
                                                 "sphere_tests_per_ray")]
                rows.append([l, b, k, f"{int(row.get('rays', 0)):,}"] +
                            [f"{c:.2f}" if c is not None else "" for c in counted])
    out += [table(["level", "backend", "rays", "ray count", "nodes / ray", "bound tests / ray",
                   "sphere tests / ray"], rows), ""]
    if renders:
        out += ["## Balls scene renders", "",
                "`BM_Render/KEY/level:N/scene:balls`: one whole render of SPD's balls scene "
                "(eye, shadow and reflection rays to depth 5, the floor, the shading) at the "
                "bench's view side, seconds (median, min-max), and the faster Embree "
                "backend's time over this one's (above 1: faster than Embree).", ""]
        rows = []
        for w in sorted({w for *_, w in renders}, reverse=True):
            for l in sorted({l for _, l, _ in renders}):
                ref = [renders[(e, l, w)] for e in EMBREE if (e, l, w) in renders]
                fastest = min(ref, key=lambda x: x.median) if ref else None
                for b in backends:
                    if (b, l, w) in renders:
                        m = renders[(b, l, w)]
                        rows.append([w, l, b, m.text(4),
                                     ratio_text(m, fastest, higher_is_better=False)])
        out += [table(["workers", "level", "backend", "render s", "faster Embree / this"],
                      rows), ""]
    out += ["## Build", "", "Seconds (median, min-max), and the ratio of the faster Embree "
            "build's time to this one's (above 1: faster than Embree).", ""]
    rows = []
    for l in levels:
        for b in backends:
            if (b, l) not in builds:
                continue
            m, bps = builds[(b, l)]
            ref = [builds[(e, l)][0] for e in EMBREE if (e, l) in builds]
            fastest = min(ref, key=lambda x: x.median) if ref else None
            rows.append([l, b, m.text(4), ratio_text(m, fastest, higher_is_better=False),
                         f"{bps:.1f}" if bps is not None else ""])
    out += [table(["level", "backend", "build s", "faster Embree / this", "bytes per sphere"],
                  rows), ""]
    summary = readme_summary(report, builds, traces, source)
    plot_data = (builds, traces, backends, levels, all_workers[0] if all_workers else 1)
    return out, summary, plot_data, len(builds), len(traces)


def write(report, source, out_dir, update_docs):
    out, summary, plot_data, n_builds, n_traces = report_text(
        report, source, " --update-docs" if update_docs else "")
    plots(*plot_data, out_dir)

    def write_text(text):
        def write_to(path):
            with open(path, "w") as f:
                f.write(text)
        return write_to

    replace_file(os.path.join(out_dir, "performance.md"), write_text("\n".join(out)))
    if update_docs:
        update_readme(summary)
        update_layouts(report)
        where = "docs/performance.md, its plots, README's summary and layouts.md's figures"
    else:
        replace_file(os.path.join(out_dir, "summary.md"), write_text(summary + "\n"))
        where = f"{shown_path(out_dir)}/: performance.md, its plots and summary.md"
    print(f"wrote {where} ({n_builds} builds, {n_traces} traces)")


README = os.path.join(ROOT, "README.md")
README_BEGIN = "<!-- performance summary: written by bench/report.py, do not edit -->"
README_END = "<!-- end of performance summary -->"
SUMMARY_LEVELS = (6, 8, 9)


def cpu_model_text(context):
    """' (CPU: NAME, family F, model M)' from the run's `cpu_model` (lscpu's model name, family
    and number, as sphereflake_bench reads them from /proc/cpuinfo), or nothing for runs made
    before it."""
    model = context.get("cpu_model")
    return f" (CPU: {model})" if model else ""


def readme_summary(report, builds, traces, source):
    """The README's speed table: the same run as docs/performance.md, fewer rows."""
    c = report.get("context", {})
    w = max((w for *_, w in traces), default=1)
    lines = [README_BEGIN, "",
             f"From {source} (commit `{c.get('sphereflake_commit', '?')}`, "
             f"{c.get('date', '?')}, `{c.get('host_name', '?')}`{cpu_model_text(c)}, "
             f"{c.get('num_cpus', '?')} "
             f"CPUs), the run [docs/performance.md](docs/performance.md) shows in full: "
             f"median Mrays/s on {plural(w, 'thread')}, and in brackets the ratio to the "
             "faster Embree "
             "backend of the same run (above 1: faster than Embree; `~` within noise).", "",
             "| level | backend | build s | bytes/sphere | " + " | ".join(KINDS) + " |",
             "|---|---|---|---|" + "---|" * len(KINDS)]
    backends = sorted({b for b, *_ in traces}, key=lambda b: (b.startswith("embree"), b))
    for l in SUMMARY_LEVELS:
        for b in backends:
            cells = []
            for k in KINDS:
                m = traces.get((b, l, k, w))
                ref = faster_embree(traces, lambda e: (e, l, k, w))
                if not m:
                    cells.append("")
                    continue
                ratio = ratio_text(m, ref).replace(" (within noise)", "~")
                cells.append(f"{m.median:.2f} ({ratio})" if ratio else f"{m.median:.2f}")
            if not any(cells):
                continue
            build = builds.get((b, l))
            lines.append(f"| {l} | {b} | " +
                         (f"{build[0].median:.3f} | {build[1]:.1f}" if build else " | ") +
                         " | " + " | ".join(cells) + " |")
    return "\n".join(lines + ["", README_END])


LAYOUTS = os.path.join(DOCS, "layouts.md")
SNIPPET = re.compile(r"<!-- report\.py: (?P<name>[\w-]+) -->(?P<text>.*?)<!-- /report\.py -->",
                     re.S)


def layouts_snippets(report):
    """The figures docs/layouts.md quotes from the run, as the sentences it quotes them in,
    by name: written between its `<!-- report.py: NAME -->` markers."""
    _, traces, extra, _ = parse(report)
    w = max((w for *_, w in traces), default=1)
    one = min((w for *_, w in traces), default=1)

    def counter(backend, level, kind, name):
        row = extra.get((backend, level, kind, one))
        return row.get(name) if row else None

    def span(values, digits):
        values = [v for v in values if v is not None]
        if not values:
            return "?"
        low, high = f"{min(values):.{digits}f}", f"{max(values):.{digits}f}"
        return low if low == high else f"{low} to {high}"

    levels = (6, 8, 9)
    # The skip array walks packets of one register's rays and counts a node once for each:
    # its nodes per ray grow with the register's width.
    skip_isa = report.get("context", {}).get("isa:skiparray", "")
    skip_lanes = {"sse2": 4, "avx2": 8, "avx512": 16}.get(skip_isa)
    packets_of = (f"{skip_lanes} rays, one {skip_isa} register" if skip_lanes
                  else "one register's rays")

    def ratio(level):
        mine = traces.get(("flake-wide", level, "reflect", w))
        theirs = faster_embree(traces, lambda e: (e, level, "reflect", w))
        return f"{mine.median / theirs.median:.2f}x" if mine and theirs else "?"

    def per_ray(backend, name, kind, at=levels):
        return span([counter(backend, l, kind, name) for l in at], 2)

    walk_levels = (6, 7, 8, 9)
    return {
        "work": (f"{per_ray('flake-wide', 'nodes_per_ray', 'primary', walk_levels)} families a "
                 f"primary ray, {per_ray('flake-wide', 'nodes_per_ray', 'random', walk_levels)} "
                 "a random one at levels 6 to 9"),
        "reflect": (f"`flake-wide` traces them at {', '.join(ratio(l) for l in levels)} the "
                    f"rate of the faster Embree backend on {plural(w, 'thread')} at levels 6, "
                    "8 and 9; the skip array, which has no order, tests every node on the "
                    f"path of a packet of {packets_of} "
                    f"({per_ray('skiparray', 'nodes_per_ray', 'reflect')} nodes per ray, each "
                    "ray of the packet counted), where the 9-ary walk visits its nearest "
                    "families first "
                    "and drops the rest once a hit is nearer "
                    f"({per_ray('flake-wide', 'nodes_per_ray', 'reflect')} families, "
                    f"{per_ray('flake-wide', 'bound_tests_per_ray', 'reflect')} bound and "
                    f"{per_ray('flake-wide', 'sphere_tests_per_ray', 'reflect')} sphere tests "
                    "per ray)"),
    }


def with_snippets(text, snippets):
    """`text` with each marked snippet replaced by its sentence from `snippets`."""
    return SNIPPET.sub(lambda m: f"<!-- report.py: {m['name']} -->"
                       f"{snippets.get(m['name'], m['text'])}<!-- /report.py -->", text)


def update_layouts(report):
    with open(LAYOUTS) as f:
        text = f.read()
    new = with_snippets(text, layouts_snippets(report))

    def write_layouts(path):
        with open(path, "w") as f:
            f.write(new)

    if new != text:
        replace_file(LAYOUTS, write_layouts)


def update_readme(text):
    with open(README) as f:
        readme = f.read()
    begin, end = readme.find(README_BEGIN), readme.find(README_END)
    if begin < 0 or end < begin:
        print("report.py: README.md has no performance summary markers; left as it is")
        return

    def write_readme(path):
        with open(path, "w") as f:
            f.write(readme[:begin] + text + readme[end + len(README_END):])

    replace_file(README, write_readme)


def has_rows(bench, wanted, scene):
    """Whether `bench --scene=SCENE` has rows matching `wanted` (it exits 2 when none)."""
    listing = subprocess.run([bench, f"--benchmark_filter={wanted}", f"--scene={scene}",
                              "--benchmark_list_tests"], capture_output=True, text=True)
    return listing.returncode == 0 and listing.stdout.strip() != ""


def run_suite(bench, levels, image, bench_filter, out):
    """One process per level and scene (or one with `bench_filter`), its repetitions randomly
    interleaved; one merged JSON. A level's 2005 and balls rows run apart: both scenes' level-9
    structures held at once do not fit in 24 GiB (the kernel killed the run)."""
    if not os.path.exists(bench):
        sys.exit(f"report.py: {bench} is missing; build it first "
                 "(cmake --build build --target sphereflake_bench, or bash .ci/bootstrap test)"
                 ", or name it with --bench")
    if bench_filter is not None:
        parts = [("filter", bench_filter, None)]
    else:
        parts = [(f"{level}", f"/level:{level}/", scene) for level in levels
                 for scene in ("2005", "balls") if has_rows(bench, f"/level:{level}/", scene)]
    merged = None
    for name, wanted, scene in parts:
        part = f"{out}.{name}.{scene}.tmp"
        command = [bench, f"--benchmark_filter={wanted}",
                   "--benchmark_enable_random_interleaving=true",
                   f"--benchmark_out={part}", "--benchmark_out_format=json"]
        if scene:
            command.append(f"--scene={scene}")
        if image:
            command.append(f"--image={image}")
        print("report.py: " + " ".join(command), flush=True)
        status = subprocess.run(command).returncode
        if status != 0:
            if os.path.exists(part):
                os.remove(part)
            sys.exit(f"report.py: sphereflake_bench failed ({' '.join(command)}: exit "
                     f"{status})")
        with open(part) as f:
            run = json.load(f)
        os.remove(part)
        if merged is None:
            merged = run
            if bench_filter is None:
                merged["context"]["sphereflake_load_avg_by_level"] = {}
        else:
            merged["benchmarks"] += run["benchmarks"]
        if bench_filter is None:
            merged["context"]["sphereflake_load_avg_by_level"][f"{name} {scene}"] = run[
                "context"].get("load_avg")

    def write_json(path):
        with open(path, "w") as f:
            json.dump(merged, f, indent=1)

    replace_file(out, write_json)
    return out


def check_docs():
    """Exit 0 when docs/performance.md and README.md's table are what bench/results.json
    gives, else 1 naming the file that disagrees: the docs quote their run, not another."""
    source = os.path.join(HERE, "results.json")
    with open(source) as f:
        report = json.load(f)
    out, summary, *_ = report_text(report, f"`{shown_path(source)}`", " --update-docs")
    with open(os.path.join(DOCS, "performance.md")) as f:
        performance = f.read()
    with open(README) as f:
        readme = f.read()
    begin, end = readme.find(README_BEGIN), readme.find(README_END)
    problems = []
    if performance != "\n".join(out):
        problems.append("docs/performance.md")
    if begin < 0 or readme[begin:end + len(README_END)] != summary:
        problems.append("README.md's performance summary")
    with open(LAYOUTS) as f:
        layouts = f.read()
    snippets = layouts_snippets(report)
    names = {m["name"] for m in SNIPPET.finditer(layouts)}
    if with_snippets(layouts, snippets) != layouts or names != set(snippets):
        problems.append("docs/layouts.md's figures from the run")
    if problems:
        sys.exit(f"report.py --check: {' and '.join(problems)} differ from what "
                 f"{shown_path(source)} gives; rewrite them with "
                 "/usr/bin/python3 bench/report.py --json bench/results.json --update-docs")
    print(f"report.py --check: docs/performance.md, README.md and layouts.md's figures agree with "
          f"{shown_path(source)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", help="report this saved JSON (of this script or of "
                        "sphereflake_bench) instead of running the suite")
    parser.add_argument("--bench", default=BENCH,
                        help="the sphereflake_bench to run (default build/bin/sphereflake_bench)")
    parser.add_argument("--levels", type=int, nargs="+", default=list(range(3, 10)),
                        help="levels to run, one process each (default 3 to 9)")
    parser.add_argument("--filter", dest="bench_filter",
                        help="one process with this --benchmark_filter instead of one per level")
    parser.add_argument("--image", type=int, help="sphereflake_bench --image=N")
    parser.add_argument("--out-dir", help="where the report goes (default build/report)")
    parser.add_argument("--out", help="where a new run saves its JSON (default "
                        "OUT_DIR/results.json; bench/results.json with --update-docs)")
    parser.add_argument("--update-docs", action="store_true",
                        help="write docs/performance.md, its plots, README.md's summary and "
                        "bench/results.json (the reference run) instead of OUT_DIR")
    parser.add_argument("--check", action="store_true",
                        help="only check that docs/performance.md and README.md's table are "
                        "what bench/results.json gives (exit 1 naming what differs)")
    args = parser.parse_args()
    if args.check:
        return check_docs()
    if args.update_docs and args.out_dir:
        parser.error("--out-dir and --update-docs name two places for one report; give one")
    out_dir = DOCS if args.update_docs else os.path.abspath(args.out_dir or DEFAULT_OUT_DIR)
    out = args.out or (os.path.join(HERE, "results.json") if args.update_docs
                       else os.path.join(out_dir, "results.json"))
    require_matplotlib()
    os.makedirs(out_dir, exist_ok=True)
    source = args.json or run_suite(args.bench, args.levels, args.image, args.bench_filter,
                                    out)
    try:
        with open(source) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        sys.exit(f"report.py: cannot read '{source}': {e}")
    if not isinstance(report, dict) or not isinstance(report.get("benchmarks"), list):
        sys.exit(f"report.py: '{source}' is not a sphereflake_bench JSON (no 'benchmarks' list)")
    write(report, f"`{shown_path(source)}`", out_dir, args.update_docs)


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Runs every fenced shell command of README.md and docs/*.md as written, at small sizes.

Each ```sh block is either run, in a scratch folder whose bench/, docs/, build/ and tools/
lead to the repository's, with `sphereflake` on PATH and its sizes made small (levels above
5 become 4, sizes 48, the bench's picture 32 pixels and its minimum time 0.01 s), or named
below with the reason it is not run here (the test or job that runs it instead). A block
that is in neither list fails the test, so a new command in the docs gets run or explained.
docs/experiments.md is a dated log of what was run then, not instructions, and is not read.

    doc_commands.py SOURCE_DIR BUILD_DIR
"""
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

# First line of a block -> why it is not run by this test.
NOT_RUN_HERE = {
    "bash .ci/bootstrap run": "run by .ci/run before the suite",
    "bash .ci/bootstrap test": "this is the suite; .ci/run runs it",
    "tools/sanitize": "rebuilds everything under ASan and UBSan (about 30 min)",
    "/usr/bin/python3 bench/report.py                 #":
        "the whole bench, 40 min; Readme.TwoCommitComparisonRunsAsWritten runs report.py "
        "on a filter, and the block's --json line is run below by itself",
    "git checkout OLD": "Readme.TwoCommitComparisonRunsAsWritten runs it in a scratch clone",
    "/usr/bin/python3 bench/report.py --update-docs": "the reference run: 40 min, rewrites docs",
    "/usr/bin/python3 bench/compare_runs.py old.json new.json -a":
        "needs two runs; Readme.TwoCommitComparisonRunsAsWritten makes and compares two",
    "PYTHONPATH=build/python /usr/bin/python3 docs/python_sweep.py":
        "Python.TheSweepExampleRuns runs it (smaller)",
    "/usr/bin/python3 bench/scale.py": "the scale run: levels 6-15, about an hour",
}

# Lines run on their own out of blocks that are not run whole.
EXTRA_LINES = [
    "/usr/bin/python3 bench/report.py --json bench/results.json --out-dir /tmp/r",
]

# A command's allowed exit codes where 0 is not the only one: idiff says 1 (WARNING) or 2
# (FAILURE) when the pictures differ, which is what its doc line shows.
ALLOWED_EXITS = {"idiff": {0, 1, 2}}


def blocks(source):
    files = [source / "README.md"] + sorted((source / "docs").glob("*.md"))
    for path in files:
        if path.name == "experiments.md":
            continue
        text = path.read_text()
        for match in re.finditer(r"^```sh\n(.*?)^```", text, re.S | re.M):
            yield path.relative_to(source), match.group(1)


def commands(block):
    """The block's commands, continuation lines joined; a for loop, or a quoted argument
    that runs over several lines (python3 -c "..."), keeps the block one command."""
    joined = block.replace("\\\n", " ")
    if joined.lstrip().startswith("for ") or any(line.count('"') % 2 for line in
                                                 joined.splitlines()):
        return [joined]
    return [line for line in joined.splitlines() if line.strip()]


def small(command):
    command = re.sub(r"--level (\d+)",
                     lambda m: "--level " + (m.group(1) if int(m.group(1)) <= 5 else "4"),
                     command)
    command = re.sub(r"--size \S+", "--size 48", command)
    command = re.sub(r"\b(sphereflake (render|compare))\b(?!.*--size)", r"\1 --size 48",
                     command)
    command = re.sub(r"--image[= ]\d+", "--image=32", command)
    command = re.sub(r"--benchmark_min_time=[\d.]+", "--benchmark_min_time=0.01", command)
    command = command.replace("/tmp/r", "r")
    return command


def allowed(command):
    for name, codes in ALLOWED_EXITS.items():
        if re.match(rf"\s*{name}\b", command):
            return codes
    return {0}


def run(command, scratch, env):
    """Runs one command (a ';' list is run part by part, each with its own allowance)."""
    whole = command.lstrip().startswith("for ") or "\n" in command.strip()
    parts = [command] if whole else command.split(";")
    for part in parts:
        if not whole:
            part = re.sub(r"\s+#.*$", "", part).strip()
        if not part:
            continue
        done = subprocess.run(["bash", "-c", part], cwd=scratch, env=env,
                              capture_output=True, text=True, timeout=300)
        ok = done.returncode in allowed(part)
        print(f"{'ok ' if ok else 'BAD'} exit {done.returncode}: {part}")
        if not ok:
            print(done.stdout[-2000:], done.stderr[-2000:], sep="\n")
            return False
    return True


def main():
    source, build = pathlib.Path(sys.argv[1]).resolve(), pathlib.Path(sys.argv[2]).resolve()
    scratch = pathlib.Path(tempfile.mkdtemp(prefix="doc-commands-"))
    try:
        for name in ("bench", "docs", "tools"):
            (scratch / name).symlink_to(source / name)
        (scratch / "build").symlink_to(build)
        env = dict(os.environ, PATH=f"{build / 'bin'}:{os.environ['PATH']}")
        failures, ran = [], 0
        for path, block in blocks(source):
            first = block.splitlines()[0]
            reason = next((why for start, why in NOT_RUN_HERE.items()
                           if first.startswith(start)), None)
            if reason:
                print(f"-- not run here ({path}): {first.strip()}: {reason}")
                continue
            if not first.lstrip().startswith(("sphereflake", "build/bin/", "PYTHONPATH=",
                                              "for ", "/usr/bin/python3")):
                failures.append(f"{path}: a block this test does not know: {first!r}")
                continue
            for command in commands(block):
                ran += 1
                if not run(small(command), scratch, env):
                    failures.append(f"{path}: {command.strip()}")
        for line in EXTRA_LINES:
            ran += 1
            if not run(small(line), scratch, env):
                failures.append(f"(extra): {line}")
        print(f"{ran} commands run")
        if failures:
            print("failed:\n  " + "\n  ".join(failures))
            return 1
        return 0
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())

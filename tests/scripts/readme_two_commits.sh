#!/usr/bin/env bash
# The README's two-commit comparison, its three lines as written, in a scratch clone of the
# repository (with a second commit in it): bench/report.py must write no tracked file, or the
# second `git checkout` refuses. The lines get a small --filter and --image so that they take
# seconds, and `cmake --build build` is the clone's link to this build's bench binary.
#   readme_two_commits.sh SOURCE_DIR SPHEREFLAKE_BENCH
set -euo pipefail
src=$1 bench=$2
git -C "$src" rev-parse --git-dir >/dev/null 2>&1 || { echo "not a git checkout: skipped"; exit 77; }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
git clone -q "$src" "$scratch/clone"
cd "$scratch/clone"
git -c user.name=test -c user.email=test@invalid commit -q --allow-empty -m "a second commit"
old=$(git rev-parse HEAD~1) new=$(git rev-parse HEAD)
mkdir -p build/bin && ln -s "$bench" build/bin/sphereflake_bench

# The fenced block that follows "Comparing two commits" in README.md.
lines=$(awk '/^Comparing two commits/ {found = 1} found && /^```sh/ {inside = 1; next}
             inside && /^```/ {exit} inside' README.md)
[[ $(grep -c . <<<"$lines") == 3 ]] || { echo "README's comparison block not found"; exit 1; }
small="--filter 'BM_Trace/skiparray/level:3/rays:random/workers:1/' --image 32"
script=$(sed -e "s/\bOLD\b/$old/; s/\bNEW\b/$new/" -e 's/cmake --build build/true/' \
             -e "s|bench/report.py --out \([a-z]*\.json\)|bench/report.py --out \1 $small|" \
             <<<"$lines")
echo "$script"
bash -euo pipefail -c "$script"
# Nothing tracked changed; the runs' JSONs are there and ignored.
[[ -z $(git status --porcelain --untracked-files=no) ]] || { git status; exit 1; }
[[ -s old.json && -s new.json ]]
echo "the README's comparison ran"

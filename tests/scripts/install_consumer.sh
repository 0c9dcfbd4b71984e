#!/usr/bin/env bash
# cmake --install of this build into a scratch prefix, then a separate project
# (tests/consumer) configured against it with find_package(sphereflake), built and run: it
# traces rays through two backends created by key.
#   install_consumer.sh SOURCE_DIR BUILD_DIR [LINK_FLAGS]
# LINK_FLAGS: what the consumer's link needs beyond the package's own (a sanitized build's
# runtime, -fsanitize=address,undefined).
set -euo pipefail
src=$1 build=$2 link_flags=${3:-}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build" --prefix "$scratch/prefix" >/dev/null
cmake -S "$src/tests/consumer" -B "$scratch/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$scratch/prefix" -DCMAKE_EXE_LINKER_FLAGS="$link_flags" >/dev/null
cmake --build "$scratch/consumer" >/dev/null
"$scratch/consumer/trace_two"

#!/usr/bin/env bash
# Installs a configured and built Gz (default: build/) into a temporary prefix, builds
# tests/consumer against it with find_package(Gz), and runs the consumer programs.
# Usage: tests/consumer/run.sh [BUILD_DIR]. Exits non-zero on any failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log" >&2; exit 1; }
# The consumer is built like the installed Gz (Release vs RelWithDebInfo ...); it is tiny.
type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
cmake -S "$root/tests/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" \
      -DCMAKE_BUILD_TYPE="${type:-Release}"
cmake --build "$tmp/build" -j"$(nproc)"
"$tmp/build/gz_consumer"
"$tmp/build/gz_consumer_io" "$tmp/triangle.png"
echo "consumer: OK (Gz installed from $build)"

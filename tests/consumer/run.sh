#!/usr/bin/env bash
# Installs a configured and built Gz (default: build/) into a temporary prefix, runs the
# installed gzrender from there, builds tests/consumer against the prefix with find_package(Gz),
# and runs the consumer programs.
# Usage: tests/consumer/run.sh [BUILD_DIR]. Exits non-zero on any failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$root/build}" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "consumer: FAILED: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log" >&2; exit 1; }

# The installed CLI, on its own: PREFIX/bin/gzrender must find PREFIX/libexec/gz/gz_import for
# the OBJ (not a seed-format mesh, so the importer runs) and PREFIX/<libdir>/gz/gz_image_oiio.so
# for the EXR and TIFF (OpenImageIO), with nothing pointing it there. Copied to a second prefix
# first, so that no path of the build or of the first prefix can be what it finds.
cp -a "$tmp/prefix" "$tmp/moved"
gzrender="$tmp/moved/bin/gzrender"
test -x "$gzrender" || fail "no bin/gzrender in the installed prefix"
mkdir "$tmp/cli"
printf 'v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n' >"$tmp/cli/square.obj"
printf '%s\n' "initFrameSize 16 16" "orthographic -1 1 -1 1 -1 1" "clearColor 0 0 0.25 1" \
    "clear" "color 1 0.5 0" "draw square.obj" "save square.png" "save square.exr" \
    "save square.tif" >"$tmp/cli/square.scene"
env -u GZ_IMPORTER -u GZ_OIIO_MODULE "$gzrender" "$tmp/cli/square.scene" --out-dir "$tmp/cli/out" \
    --stats >"$tmp/cli/stats.txt" || fail "installed gzrender exited with status $?"
# The first save's stats: the importer delivered the square's two triangles.
head -n 1 "$tmp/cli/stats.txt" | grep -q '"triangles":2,' || fail "stats: $(cat "$tmp/cli/stats.txt")"
magic() { head -c "$2" "$1" | od -An -tx1 | tr -d ' \n'; }
[ "$(magic "$tmp/cli/out/square.png" 8)" = 89504e470d0a1a0a ] || fail "square.png is not a PNG"
[ "$(magic "$tmp/cli/out/square.exr" 4)" = 762f3101 ] || fail "square.exr is not an OpenEXR file"
case "$(magic "$tmp/cli/out/square.tif" 4)" in
    49492a00 | 4d4d002a) ;;
    *) fail "square.tif is not a TIFF" ;;
esac
# The same script rendered by the build's own gzrender writes the same PNG, byte for byte.
"$build/bin/gzrender" "$tmp/cli/square.scene" --out-dir "$tmp/cli/ref" >/dev/null
cmp -s "$tmp/cli/out/square.png" "$tmp/cli/ref/square.png" ||
    fail "the installed gzrender's PNG differs from the build's"
echo "consumer: installed gzrender imported square.obj and wrote PNG, EXR and TIFF"

# The consumer is built like the installed Gz (Release vs RelWithDebInfo ...); it is tiny. It is
# built against the moved prefix, whose importer and module it must find through the package
# alone: the prefix Gz was configured with holds neither.
type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
cmake -S "$root/tests/consumer" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$tmp/moved" \
      -DCMAKE_BUILD_TYPE="${type:-Release}"
cmake --build "$tmp/build" -j"$(nproc)"
"$tmp/build/gz_consumer"
env -u GZ_IMPORTER -u GZ_OIIO_MODULE "$tmp/build/gz_consumer_io" "$tmp/triangle.png"
echo "consumer: OK (Gz installed from $build)"

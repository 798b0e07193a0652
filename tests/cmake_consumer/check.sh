#!/bin/sh
# Builds the C-only consumer beside this file both ways (add_subdirectory, and find_package after cmake --install
# to a temporary prefix), runs each on a mesh and checks the 46 joint lines.
#     sh tests/cmake_consumer/check.sh MESH.obj [WORK_DIR]
# Static library (the default): the consumer's C linker must get libm from skelfit::skelfit.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
mesh=$1
if [ $# -ge 2 ]; then
	work=$2
else
	work=$(mktemp -d "${TMPDIR:-/tmp}/skelfit_consumer.XXXXXX")
	trap 'rm -rf "$work"' EXIT
fi
jobs=${SKELFIT_JOBS:-2}

# Runs one consumer build on the mesh: 46 "name x y z" lines and exit 0.
run() {
	lines=$("$2/minimal" "$mesh" | grep -cE '^[a-z][a-z0-9_]* [-0-9.e+]+ [-0-9.e+]+ [-0-9.e+]+$') || {
		echo "$1: minimal failed"
		exit 1
	}
	if [ "$lines" -ne 46 ]; then
		echo "$1: $lines joint lines, not 46"
		exit 1
	fi
	echo "$1: 46 joints"
}

cmake -S "$here" -B "$work/subdirectory" -DSKELFIT_CONSUMER_MODE=subdirectory -DSKELFIT_SOURCE_DIR="$src" >/dev/null
cmake --build "$work/subdirectory" -j "$jobs" >/dev/null
run add_subdirectory "$work/subdirectory"

cmake -S "$src" -B "$work/library" -DCMAKE_INSTALL_PREFIX="$work/prefix" >/dev/null
cmake --build "$work/library" -j "$jobs" >/dev/null
cmake --install "$work/library" >/dev/null
cmake -S "$here" -B "$work/package" -DSKELFIT_CONSUMER_MODE=package -DSKELFIT_SOURCE_DIR="$src" \
	-DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/package" -j "$jobs" >/dev/null
run find_package "$work/package"

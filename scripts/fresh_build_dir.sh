#!/usr/bin/env bash
# fresh_build_dir.sh SOURCE_DIR BUILD_DIR
# A CMake build folder remembers the absolute paths of its sources and of
# itself (CMakeCache.txt: CMAKE_HOME_DIRECTORY, CMAKE_CACHEFILE_DIR); in a
# copied or moved checkout CMake then stops ("the current CMakeCache.txt
# directory ... is different"). When BUILD_DIR was configured for another
# path, this removes it (its object files and dependency files name the old
# paths too), saying so in one line, so that the next configure starts fresh.
# Exit 0 in every case but bad arguments.
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: $0 SOURCE_DIR BUILD_DIR" >&2
  exit 2
fi
source_dir=$(realpath -m "$1")
build_dir=$(realpath -m "$2")
cache="$build_dir/CMakeCache.txt"
[ -f "$cache" ] || exit 0
cached() { sed -n "s/^$1:INTERNAL=//p" "$cache" | head -1; }
old_source=$(cached CMAKE_HOME_DIRECTORY)
old_build=$(cached CMAKE_CACHEFILE_DIR)
[ -n "$old_source" ] && old_source=$(realpath -m "$old_source")
[ -n "$old_build" ] && old_build=$(realpath -m "$old_build")
if [ "$old_source" != "$source_dir" ] || [ "$old_build" != "$build_dir" ]; then
  echo "setup: $2 was configured for ${old_source:-an unknown source} (build ${old_build:-?}), not $source_dir: a copied or moved checkout; removing it to configure afresh"
  rm -rf "$build_dir"
fi

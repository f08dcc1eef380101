#!/bin/sh
# build-map-library end to end: usage: build_map_library_app_test.sh WRITER APP WORKDIR
set -eu
writer=$1 app=$2 dir=$3
rm -rf "$dir"
mkdir -p "$dir"
"$writer" "$dir/windows.h5"
"$app" --data "$dir/windows.h5" --output "$dir/lib" >"$dir/out.txt"
cat "$dir/out.txt"
grep -q "4 maps from 4 windows of 1 shard(s)" "$dir/out.txt"
grep -q "3 distinct codes" "$dir/out.txt"
grep -q "\[2, 1, 0, 0, -1, 1\]       2   50.0%" "$dir/out.txt"
test -f "$dir/lib/index.json"
test -f "$dir/lib/maps.h5"
"$app" --data "$dir" --output "$dir/lib2" --max-maps 1 | grep -q "1 maps from 1 windows"
"$app" --help | grep -q -- "--max-maps"
# A missing input is an input error (exit 2) whose message names it.
set +e
"$app" --data "$dir/missing.h5" --output "$dir/lib3" 2>"$dir/err.txt"
rc=$?
set -e
test "$rc" -eq 2
grep -q "missing.h5" "$dir/err.txt"
echo "build-map-library app test: ok"

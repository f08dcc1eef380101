#!/usr/bin/env bash
# scripts/check-format.sh on a scratch tree: a file laid out as .clang-format says passes, one
# that is not fails naming the file. Exit 77 (skipped) without clang-format.
#   check_format_test.sh CHECK_FORMAT_SH SOURCE_DIR WORK_DIR
set -euo pipefail
CHECK=$1 SRC=$2 WORK=$3
rm -rf "$WORK"
mkdir -p "$WORK/libinteracttraj"
cp "$SRC/.clang-format" "$WORK/"
printf 'int add(int a, int b) { return a + b; }\n' > "$WORK/libinteracttraj/good.cc"
set +e
out=$(bash "$CHECK" "$WORK" 2>&1); rc=$?
set -e
[ "$rc" -eq 77 ] && { echo "$out"; exit 77; }
[ "$rc" -eq 0 ] || { echo "FAIL: a well-formatted tree was refused ($rc): $out"; exit 1; }
printf 'int  add( int a,int b ){return a+b;}\n' > "$WORK/libinteracttraj/bad.cc"
set +e
out=$(bash "$CHECK" "$WORK" 2>&1); rc=$?
set -e
[ "$rc" -eq 1 ] || { echo "FAIL: a misformatted file passed ($rc): $out"; exit 1; }
echo "$out" | grep -q "libinteracttraj/bad.cc does not follow" || { echo "FAIL: the file is not named: $out"; exit 1; }
echo "$out" | grep -q "good.cc does not follow" && { echo "FAIL: the good file was named: $out"; exit 1; }
echo "check_format_test: ok"

#!/usr/bin/env bash
# Checks that every C++ file of the tree follows .clang-format (issue 12 item 7): exit 0 when
# clang-format would change nothing, 1 (with the files and the first differences) when it would,
# 77 (skipped) when no clang-format is installed. Run by ctest as format.check.
#
#   scripts/check-format.sh [ROOT]
# To apply the layout: git ls-files '*.cc' '*.h' | xargs clang-format -i
set -euo pipefail
ROOT=${1:-$(cd "$(dirname "$0")/.." && pwd)}
CF=""
for c in clang-format clang-format-14 clang-format-15 clang-format-16; do
  if command -v "$c" >/dev/null 2>&1; then CF=$c; break; fi
done
if [ -z "$CF" ]; then
  echo "check-format: no clang-format installed (Debian: clang-format); skipped"
  exit 77
fi
cd "$ROOT"
if [ "$(git rev-parse --show-toplevel 2>/dev/null)" = "$(pwd -P)" ]; then
  mapfile -t files < <(git ls-files '*.cc' '*.h' | grep -v '^tests/data/')
else
  mapfile -t files < <(find apps bench examples fuzz libinteracttraj tests -name '*.cc' -o -name '*.h' | grep -v '^tests/data/' | sort)
fi
bad=0
for f in "${files[@]}"; do
  if ! "$CF" --style=file --dry-run -Werror "$f" >/dev/null 2>&1; then
    bad=$((bad + 1))
    echo "check-format: $f does not follow .clang-format; the first differences:"
    "$CF" --style=file "$f" | diff "$f" - | head -n 12 || true
  fi
done
if [ "$bad" -gt 0 ]; then
  echo "check-format: $bad of ${#files[@]} files differ; apply with: git ls-files '*.cc' '*.h' | xargs $CF -i"
  exit 1
fi
echo "check-format: all ${#files[@]} C++ files follow .clang-format ($($CF --version | head -1))"

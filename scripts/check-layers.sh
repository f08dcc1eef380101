#!/usr/bin/env bash
# Checks that the includes of the library agree with its layer list (libinteracttraj/CMakeLists.txt).
#
#   scripts/check-layers.sh [ROOT]        (ROOT: the source tree, default this script's tree)
#
# The rule is direct, not transitive: a file of module M (libinteracttraj/src/M/ and
# libinteracttraj/include/interacttraj/M/) may include "interacttraj/X/..." only when X is M or is
# named in M's USES; reaching X through another module does not count. Also:
#   * every module in USES is defined above M in the list (the layers point one way);
#   * every name in USES is included by some file of M (the list says no more than the code);
#   * "X/..." private headers (libinteracttraj/src/X/) are included by module X only, and never
#     from a public header;
#   * every folder under src/ and include/interacttraj/ is a module of the list.
# Every problem is printed (file:line and what to change); exit status 1 when there is one, 0 when
# none. Run by ctest as layers.includes; tests/layers/check_layers_test.sh tests this script.
set -euo pipefail
ROOT=${1:-$(cd "$(dirname "$0")/.." && pwd)}
LIST=$ROOT/libinteracttraj/CMakeLists.txt
SRC=$ROOT/libinteracttraj/src
INC=$ROOT/libinteracttraj/include/interacttraj
[ -f "$LIST" ] || { echo "check-layers: $LIST not found" >&2; exit 2; }

# The layer list, one line per itraj_add_module() call in file order: "name use1 use2 ...".
# Comments are dropped and a call may span lines.
layers=$(sed 's/#.*$//' "$LIST" | tr '\n' ' ' | grep -o 'itraj_add_module([^)]*)' |
         sed 's/^itraj_add_module(//; s/)$//' |
         awk '{ line = $1; on = 0
                for (i = 2; i <= NF; ++i) {
                  if ($i ~ /^(USES|DEPS|PRIVATE_DEPS|EXTRA_SOURCES)$/) { on = ($i == "USES"); continue }
                  if (on) line = line " " $i
                }
                print line }')
[ -n "$layers" ] || { echo "check-layers: no itraj_add_module() call in $LIST" >&2; exit 2; }

declare -A uses=() defined=() used=()
problems=0
problem() { echo "$1"; problems=$((problems + 1)); }

while read -r name deps; do
  [ -z "${defined[$name]:-}" ] || problem "$LIST: module '$name' is defined twice"
  for d in $deps; do
    [ -n "${defined[$d]:-}" ] ||
      problem "$LIST: module '$name' uses '$d', which is not defined above it (a module may use only the modules above it)"
  done
  defined[$name]=1
  uses[$name]=" $deps "
done <<< "$layers"

for dir in "$SRC"/*/ "$INC"/*/; do
  [ -d "$dir" ] || continue
  d=$(basename "$dir")
  [ -n "${defined[$d]:-}" ] || problem "${dir%/}: folder '$d' is not a module of the layer list ($LIST)"
done

nincludes=0
while read -r name _; do
  for base in "$SRC/$name" "$INC/$name"; do
    [ -d "$base" ] || continue
    public=0
    [ "$base" = "$INC/$name" ] && public=1
    # file:line:#include "path"
    while IFS= read -r hit; do
      file=${hit%%:*}; rest=${hit#*:}; line=${rest%%:*}
      path=""; [[ ${rest#*:} =~ \"([^\"]*)\" ]] && path=${BASH_REMATCH[1]}
      nincludes=$((nincludes + 1))
      where="${file#"$ROOT"/}:$line"
      if [[ $path == interacttraj/*/* ]]; then
        x=${path#interacttraj/}; x=${x%%/*}
        if [ -z "${defined[$x]:-}" ]; then
          problem "$where: module '$name' includes \"$path\", but '$x' is not a module of the layer list"
        elif [ "$x" != "$name" ]; then
          used[$name:$x]=1
          [[ ${uses[$name]} == *" $x "* ]] ||
            problem "$where: module '$name' includes \"$path\" of module '$x', which is not in its USES ($LIST: add '$x' to '$name''s USES if it is below '$name', or move the code)"
        fi
      elif [[ $path == */* ]]; then
        x=${path%%/*}
        [ -n "${defined[$x]:-}" ] || continue  # not one of ours (e.g. a generated or third-party path)
        if [ "$x" != "$name" ]; then
          problem "$where: module '$name' includes \"$path\", a private header of module '$x' (libinteracttraj/src/$x/); only '$x' may include it"
        elif [ $public = 1 ]; then
          problem "$where: the public header includes \"$path\", a private header (libinteracttraj/src/$x/); installed headers cannot reach it"
        fi
      fi
    done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$base" || true)
  done
  for d in ${uses[$name]}; do
    [ -n "${used[$name:$d]:-}" ] ||
      problem "$LIST: module '$name' uses '$d' but no file of '$name' includes a header of '$d' (drop it from USES)"
  done
done <<< "$layers"

nmodules=$(wc -l <<< "$layers")
if [ $problems -gt 0 ]; then
  echo "check-layers: $problems problem(s) in $nmodules modules ($nincludes quoted includes read)"
  exit 1
fi
echo "check-layers: $nmodules modules, $nincludes quoted includes: every include is of the module itself or of a module in its USES, and every USES entry is included"

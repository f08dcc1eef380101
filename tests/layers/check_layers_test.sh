#!/usr/bin/env bash
# Tests scripts/check-layers.sh on a tiny fake tree (run by ctest as layers.checker_catches_violations):
# the clean tree passes, and each planted violation fails with a message naming it.
#   tests/layers/check_layers_test.sh CHECKER WORKDIR
set -euo pipefail
CHECKER=$1
WORK=$2
rm -rf "$WORK"
mkdir -p "$WORK"

# base/: modules a (bottom), b USES a, c USES a b; c's list entry spans lines and has a comment.
make_base() {
  local t=$1
  mkdir -p "$t/libinteracttraj/src/"{a,b,c} "$t/libinteracttraj/include/interacttraj/"{a,b,c}
  cat > "$t/libinteracttraj/CMakeLists.txt" <<'LIST'
# The layer list of the fake tree.
itraj_add_module(a DEPS Threads::Threads)
itraj_add_module(b USES a PRIVATE_DEPS zlib)
itraj_add_module(c USES a   # c reads a's values
                        b
                 PRIVATE_DEPS nlohmann_json::nlohmann_json)
LIST
  printf '#pragma once\nint a();\n' > "$t/libinteracttraj/include/interacttraj/a/a.h"
  printf '#include "interacttraj/a/a.h"\n#include "a/detail.h"\nint a() { return 1; }\n' > "$t/libinteracttraj/src/a/a.cc"
  printf '#pragma once\n' > "$t/libinteracttraj/src/a/detail.h"
  printf '#pragma once\n#include "interacttraj/a/a.h"\nint b();\n' > "$t/libinteracttraj/include/interacttraj/b/b.h"
  printf '#include "interacttraj/b/b.h"\n#include <vector>\nint b() { return a(); }\n' > "$t/libinteracttraj/src/b/b.cc"
  printf '#pragma once\nint c();\n' > "$t/libinteracttraj/include/interacttraj/c/c.h"
  printf '#include "interacttraj/c/c.h"\n#include "interacttraj/b/b.h"\n  #  include "interacttraj/a/a.h"\nint c() { return a() + b(); }\n' > "$t/libinteracttraj/src/c/c.cc"
}

failures=0
# expect NAME RC PATTERN: runs the checker on $WORK/NAME, wants exit status RC and PATTERN in its output.
expect() {
  local name=$1 want_rc=$2 pattern=$3 rc=0 out
  out=$(bash "$CHECKER" "$WORK/$name" 2>&1) || rc=$?
  if [ "$rc" != "$want_rc" ]; then
    echo "FAIL $name: expected exit status $want_rc, found $rc; output:"; echo "$out"; failures=$((failures + 1)); return
  fi
  if ! grep -qE -- "$pattern" <<< "$out"; then
    echo "FAIL $name: output does not match '$pattern'; output:"; echo "$out"; failures=$((failures + 1)); return
  fi
  echo "ok   $name"
}
# case NAME: a copy of the base tree to plant one violation in.
case_tree() { cp -r "$WORK/base" "$WORK/$1"; echo "$WORK/$1/libinteracttraj"; }

make_base "$WORK/base"
expect base 0 "3 modules, .* every include is of the module itself or of a module in its USES"

# A lower module includes a higher one (against the layers).
t=$(case_tree upward)
printf '#include "interacttraj/c/c.h"\n' >> "$t/src/a/a.cc"
expect upward 1 "src/a/a.cc:4: module 'a' includes \"interacttraj/c/c.h\" of module 'c', which is not in its USES"

# The rule is direct: c reaches a through b, but an include of a needs 'a' in c's USES.
t=$(case_tree transitive_only)
sed -i 's/itraj_add_module(c USES a   # c reads a.s values/itraj_add_module(c USES   # c reads b/' "$t/CMakeLists.txt"
expect transitive_only 1 "src/c/c.cc:3: module 'c' includes \"interacttraj/a/a.h\" of module 'a', which is not in its USES"

# A public header includes a module it does not use.
t=$(case_tree public_header)
printf '#include "interacttraj/c/c.h"\n' >> "$t/include/interacttraj/b/b.h"
expect public_header 1 "include/interacttraj/b/b.h:4: module 'b' includes \"interacttraj/c/c.h\" of module 'c'"

# Another module's private header (src/a/detail.h), even though c uses a.
t=$(case_tree private_header)
printf '#include "a/detail.h"\n' >> "$t/src/c/c.cc"
expect private_header 1 "src/c/c.cc:5: module 'c' includes \"a/detail.h\", a private header of module 'a'"

# A public header includes its own module's private header.
t=$(case_tree public_includes_private)
printf '#include "a/detail.h"\n' >> "$t/include/interacttraj/a/a.h"
expect public_includes_private 1 "include/interacttraj/a/a.h:3: the public header includes \"a/detail.h\", a private header"

# USES names a module no file includes.
t=$(case_tree unused_use)
sed -i 's/^#include "interacttraj\/a\/a.h"$//' "$t/include/interacttraj/b/b.h"
expect unused_use 1 "module 'b' uses 'a' but no file of 'b' includes a header of 'a'"

# USES names a module defined below (the list's order is the layering).
t=$(case_tree order)
sed -i 's/itraj_add_module(a DEPS Threads::Threads)/itraj_add_module(a USES b)/' "$t/CMakeLists.txt"
printf '#include "interacttraj/b/b.h"\n' >> "$t/src/a/a.cc"
expect order 1 "module 'a' uses 'b', which is not defined above it"

# A folder of code that is not in the layer list.
t=$(case_tree unlisted)
mkdir -p "$t/src/d" && printf 'int d() { return 0; }\n' > "$t/src/d/d.cc"
expect unlisted 1 "src/d: folder 'd' is not a module of the layer list"

# An include of interacttraj/<x>/ where x is no module at all.
t=$(case_tree unknown)
printf '#include "interacttraj/zzz/z.h"\n' >> "$t/src/b/b.cc"
expect unknown 1 "module 'b' includes \"interacttraj/zzz/z.h\", but 'zzz' is not a module"

# Several problems at once are all reported, and counted.
t=$(case_tree several)
printf '#include "interacttraj/c/c.h"\n' >> "$t/src/a/a.cc"
printf '#include "interacttraj/c/c.h"\n' >> "$t/src/b/b.cc"
expect several 1 "check-layers: 2 problem\(s\) in 3 modules"

if [ $failures -gt 0 ]; then echo "$failures case(s) failed"; exit 1; fi
echo "all cases passed"

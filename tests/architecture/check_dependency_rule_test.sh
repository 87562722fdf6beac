#!/usr/bin/env bash
# The dependency-rule check (check_dependency_rule.sh) on made-up trees: a clean one passes,
# and each kind of forbidden include is caught with the file named.
# Usage: check_dependency_rule_test.sh SOURCE_DIR
set -u
check=${1:?usage: check_dependency_rule_test.sh SOURCE_DIR}/tests/architecture/check_dependency_rule.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# A tree with one file per folder that includes only what it may.
make_tree() {
  rm -rf "$work/tree" && mkdir -p "$work/tree"
  local folder
  for folder in shared/util firmware/core firmware/linux host/common host/sim host/export hil/plant; do
    mkdir -p "$work/tree/$folder"
  done
  echo '#include <cstdint>' > "$work/tree/shared/util/a.h"
  echo '#include "shared/util/a.h"' > "$work/tree/firmware/core/b.h"
  echo '#include "firmware/core/b.h"' > "$work/tree/firmware/linux/c.cpp"
  echo '#include "shared/util/a.h"' > "$work/tree/host/common/d.h"
  echo '#include "host/common/d.h"' > "$work/tree/host/sim/e.h"
  echo '#include "host/sim/e.h"' > "$work/tree/host/export/f.cpp"
  echo '#include "host/sim/e.h"' > "$work/tree/hil/plant/g.cpp"
}

expect() {  # expect pass|fail WHAT [GREP_FOR]
  local want=$1 what=$2 pattern=${3:-}
  local output status
  output=$("$check" "$work/tree" 2>&1)
  status=$?
  if [ "$want" = pass ] && [ $status -ne 0 ]; then
    echo "FAIL: $what: the check refused a clean tree:"; echo "$output"; failures=$((failures + 1))
  elif [ "$want" = fail ] && { [ $status -eq 0 ] || ! grep -q "$pattern" <<< "$output"; }; then
    echo "FAIL: $what: not caught (status $status):"; echo "$output"; failures=$((failures + 1))
  else
    echo "ok   $what"
  fi
}

make_tree
expect pass "a clean tree"

make_tree
echo '#include "host/sim/e.h"' >> "$work/tree/host/common/d.h"
expect fail "host/common including host/sim (upwards)" "host/common/d.h"

make_tree
echo '#include "host/export/f.h"' >> "$work/tree/hil/plant/g.cpp"
expect fail "hil including host/export" "hil/plant/g.cpp"

make_tree
echo '#include "firmware/core/b.h"' >> "$work/tree/hil/plant/g.cpp"
expect fail "hil including the firmware" "hil/plant/g.cpp"

make_tree
echo '#include "host/common/d.h"' >> "$work/tree/shared/util/a.h"
expect fail "shared including host" "shared/util/a.h"

make_tree
echo '#include "firmware/linux/c.h"' >> "$work/tree/firmware/core/b.h"
expect fail "firmware/core including firmware/linux" "firmware/core/b.h"

make_tree
echo '#include <unistd.h>' >> "$work/tree/firmware/core/b.h"
expect fail "firmware/core including an OS header" "firmware/core/b.h"

make_tree
mkdir -p "$work/tree/host/newfolder"
echo '#include "host/common/d.h"' > "$work/tree/host/newfolder/h.cpp"
expect fail "a host folder with no place in the layering" "host/newfolder"

[ $failures -eq 0 ] && echo "the check catches every forbidden include tried"
exit $((failures > 0))

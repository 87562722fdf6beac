#!/usr/bin/env bash
# Runs shellcheck (warnings and errors) on every shell script of the project: the tracked *.sh
# files and the scripts without a suffix whose first line names bash or sh (hil/vm/run ...).
# Files meant to be sourced (hil/vm/*.sh without a #! line) are checked through the script that
# sources them (-x), where their variables are set. Exits 77 (skipped) without shellcheck or
# outside a git work tree.
# Usage: check_shell_scripts.sh SOURCE_DIR
set -u
root=${1:?usage: check_shell_scripts.sh SOURCE_DIR}
command -v shellcheck > /dev/null || { echo "SKIPPED: shellcheck is not installed"; exit 77; }
git -C "$root" rev-parse --is-inside-work-tree > /dev/null 2>&1 ||
  { echo "SKIPPED: $root is not a git work tree"; exit 77; }
cd "$root" || exit 2
scripts=()
while IFS= read -r -d '' file; do
  [ -f "$file" ] || continue
  first=$(head -c 100 "$file" | tr -d '\0' | head -n 1)
  case $first in
    '#!'*bash* | '#!'*/sh) scripts+=("$file") ;;
  esac
done < <(git ls-files -z)
status=0
for script in "${scripts[@]}"; do
  if ! (cd "$(dirname "$script")" && shellcheck -x --severity=warning "$(basename "$script")"); then
    echo "shellcheck: $script has the findings above"
    status=1
  fi
done
echo "checked ${#scripts[@]} scripts"
exit $status

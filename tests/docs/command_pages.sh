#!/usr/bin/env bash
# The command reference pages (docs/commands/*.md) hold the programs' own --help, so the two
# cannot drift: each block the page marks
#
#   <!-- help: PROGRAM [SUBCOMMAND] [options|settings] -->
#   ```text
#   ...
#   ```
#
# must be exactly what `PROGRAM [SUBCOMMAND] --help` prints; with `options`, the part before its
# "Settings" list, with `settings`, that list alone (the settings are the same for every command
# that takes them, so a page shows them once).
#
# Usage: command_pages.sh check BUILD_DIR SOURCE_DIR   exit 1, naming each block that differs
#        command_pages.sh write BUILD_DIR SOURCE_DIR   rewrite the blocks from the programs
# PROGRAM is looked up in BUILD_DIR/bin.
set -u
export LC_ALL=C
mode=${1:?usage: command_pages.sh check|write BUILD_DIR SOURCE_DIR}
build_dir=${2:?usage: command_pages.sh check|write BUILD_DIR SOURCE_DIR}
source_dir=${3:?usage: command_pages.sh check|write BUILD_DIR SOURCE_DIR}
case $mode in check | write) ;; *) echo "command_pages.sh: mode is check or write, got '$mode'" >&2; exit 2 ;; esac

# help_text PROGRAM [SUBCOMMAND] [options|settings]: what the page's block must hold.
help_text() {
  local part=all words=("$@")
  case ${words[-1]} in
    options | settings) part=${words[-1]}; unset 'words[-1]' ;;
  esac
  local program=$build_dir/bin/${words[0]}
  if [ ! -x "$program" ]; then
    echo "command_pages.sh: $program is not built" >&2
    return 2
  fi
  local text
  text=$("$program" "${words[@]:1}" --help) || {
    echo "command_pages.sh: '${words[*]} --help' failed" >&2
    return 2
  }
  case $part in
    all) printf '%s\n' "$text" ;;
    options) printf '%s\n' "$text" | awk '/^Settings \(/ { exit } { print }' ;;
    settings) printf '%s\n' "$text" | awk '/^Settings \(/ { found = 1 } found { print }' ;;
  esac
}

status=0
pages=("$source_dir"/docs/commands/*.md)
[ -e "${pages[0]}" ] || { echo "command_pages.sh: no pages in $source_dir/docs/commands" >&2; exit 2; }
for page in "${pages[@]}"; do
  output=$(mktemp) || exit 2
  line_number=0
  in_block=0
  marker=
  while IFS= read -r line || [ -n "$line" ]; do
    line_number=$((line_number + 1))
    if [ $in_block = 0 ] && [[ $line =~ ^'<!-- help: '(.*)' -->'$ ]]; then
      marker=${BASH_REMATCH[1]}
      marker_line=$line_number
      printf '%s\n' "$line" >>"$output"
      in_block=1
      continue
    fi
    if [ $in_block = 1 ]; then
      if [ "$line" != '```text' ]; then
        echo "${page#"$source_dir"/}:$line_number: a help marker must be followed by a \`\`\`text block" >&2
        status=1
        in_block=0
        printf '%s\n' "$line" >>"$output"
        continue
      fi
      in_block=2
      block=
      continue
    fi
    if [ $in_block = 2 ]; then
      if [ "$line" = '```' ]; then
        read -r -a words <<<"$marker"
        expected=$(help_text "${words[@]}") || { rm -f "$output"; exit 2; }
        if [ "$block" != "$expected"$'\n' ] && [ "$block" != "$expected" ]; then
          if [ "$mode" = check ]; then
            echo "${page#"$source_dir"/}:$marker_line: the block differs from '$marker' --help:" >&2
            diff <(printf '%s' "$block") <(printf '%s\n' "$expected") | head -20 >&2
            status=1
          fi
        fi
        printf '%s\n%s\n%s\n' '```text' "$expected" '```' >>"$output"
        in_block=0
        continue
      fi
      block+=$line$'\n'
      continue
    fi
    printf '%s\n' "$line" >>"$output"
  done <"$page"
  if [ $in_block != 0 ]; then
    echo "${page#"$source_dir"/}: the block of '$marker' is not closed" >&2
    status=1
  fi
  if [ "$mode" = write ] && [ $status = 0 ] && ! cmp -s "$output" "$page"; then
    mv "$output" "$page"
    echo "command_pages.sh: wrote ${page#"$source_dir"/}"
  else
    rm -f "$output"
  fi
done
exit $status

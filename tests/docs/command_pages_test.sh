#!/usr/bin/env bash
# The command-page check (command_pages.sh) on a made-up tree: a page whose blocks are the
# program's --help passes; a changed line, a block of the wrong part and an unclosed block fail
# naming the page; write mends a stale block and leaves the prose alone.
# Usage: command_pages_test.sh SOURCE_DIR
set -u
script=${1:?usage: command_pages_test.sh SOURCE_DIR}/tests/docs/command_pages.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
mkdir -p "$work/build/bin" "$work/tree/docs/commands"
# A program with a help of two parts, as ep's commands that take settings print it.
cat >"$work/build/bin/tool" <<'PROGRAM'
#!/usr/bin/env bash
[ "$1" = sub ] && [ "$2" = --help ] && printf 'Usage: tool sub\n\nOptions:\n  --x N\n\nSettings (all of them):\n  --a.b VALUE\n' && exit 0
[ "$1" = --help ] && printf 'Usage: tool\n' && exit 0
exit 2
PROGRAM
chmod +x "$work/build/bin/tool"
page=$work/tree/docs/commands/tool.md
good_page() {
  printf '%s\n' '# tool' 'Prose stays.' '<!-- help: tool -->' '```text' 'Usage: tool' '```' \
    '<!-- help: tool sub options -->' '```text' 'Usage: tool sub' '' 'Options:' '  --x N' '```' \
    '<!-- help: tool sub settings -->' '```text' 'Settings (all of them):' '  --a.b VALUE' '```' \
    'The end.' >"$page"
}
expect() {  # expect STATUS WHAT MODE [GREP]: the script's exit status (and a word of its message)
  local want=$1 what=$2 mode=$3 pattern=${4:-}
  "$script" "$mode" "$work/build" "$work/tree" >"$work/out" 2>&1
  local got=$?
  if [ $got != "$want" ] || { [ -n "$pattern" ] && ! grep -q -- "$pattern" "$work/out"; }; then
    echo "FAIL: $what: exit $got (want $want)"; cat "$work/out"; failures=$((failures + 1))
  else
    echo "ok: $what"
  fi
}
good_page
expect 0 "blocks that are the program's help pass" check
sed -i 's/  --x N/  --x M/' "$page"
expect 1 "a changed option line fails naming the page" check "tool.md:7"
good_page
sed -i 's/<!-- help: tool sub settings -->/<!-- help: tool sub options -->/' "$page"
expect 1 "a block of the wrong part fails" check "tool.md:14"
good_page
head -n 16 "$page" >"$work/cut" && mv "$work/cut" "$page"
expect 1 "an unclosed block fails" check "not closed"
good_page
sed -i 's/  --x N/  --stale/' "$page"
expect 0 "write mends a stale block" write "wrote ${page#"$work/tree/"}"
expect 0 "and the page then passes" check
if ! grep -q '^Prose stays.$' "$page" || ! grep -q '^The end.$' "$page"; then
  echo "FAIL: write changed the prose"
  failures=$((failures + 1))
fi
[ $failures = 0 ]

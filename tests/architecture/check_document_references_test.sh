#!/usr/bin/env bash
# The document-reference check (check_document_references.sh) on a made-up git tree: its good
# references pass, and a dangling one of each kind is caught with the file and line named.
# The made-up names are built from variables so that this file names no missing document itself.
# Usage: check_document_references_test.sh SOURCE_DIR
set -u
check=${1:?usage: check_document_references_test.sh SOURCE_DIR}/tests/architecture/check_document_references.sh
if ! command -v git >/dev/null; then
  echo "SKIPPED: git is not installed"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
good=guide    # docs/<good>.md exists in the tree
start=README  # so does <start>.md
gone=gone     # nothing of this name does

# A tree whose every reference resolves, plus names that are no references: files the programs
# write, absolute paths, URLs, and data that is not scanned.
make_tree() {
  rm -rf "$work/tree" && mkdir -p "$work/tree/docs/figures" "$work/tree/src"
  printf '# Guide\nBack to [the start](../%s.md); the design is in docs/%s.md.\n' "$start" \
    "$good" > "$work/tree/docs/$good.md"
  printf '# Start\nSee [the guide](docs/%s.md#guide) and the data in docs/figures/.\n' "$good" \
    > "$work/tree/$start.md"
  {
    echo "// Why: docs/$good.md section 2."
    echo "// Writes DIR/summary.md and muscles.md; /tmp/x/$gone.md; https://example.org/$gone.md"
  } > "$work/tree/src/a.cpp"
  echo "docs/$gone.md" > "$work/tree/docs/figures/data.txt"
  echo "{\"see\": \"docs/$gone.md\"}" > "$work/tree/src/data.json"
  git -C "$work/tree" init -q && git -C "$work/tree" add -A
}

# expect pass|fail WHAT [REPORT]: with fail, REPORT must be the check's whole output, so the
# good references beside the dangling one are not reported.
expect() {
  local want=$1 what=$2 wanted_report=${3:-}
  local output status
  output=$("$check" "$work/tree" 2>&1)
  status=$?
  if [ "$want" = pass ] && [ $status -ne 0 ]; then
    echo "FAIL: $what: the check refused a tree without dangling references:"; echo "$output"
    failures=$((failures + 1))
  elif [ "$want" = fail ] && { [ $status -ne 1 ] || [ "$output" != "$wanted_report" ]; }; then
    echo "FAIL: $what: not reported as '$wanted_report' alone (status $status):"; echo "$output"
    failures=$((failures + 1))
  else
    echo "ok   $what"
  fi
}

make_tree
expect pass "good references, output names, absolute paths, URLs and data"

make_tree
echo "// See docs/$gone.md." >> "$work/tree/src/a.cpp" && git -C "$work/tree" add -A
expect fail "a path under docs/ in a comment" \
  "src/a.cpp:3: names docs/$gone.md, which is not in the repository"

make_tree
echo "[gone](../$gone.md)" >> "$work/tree/docs/$good.md" && git -C "$work/tree" add -A
expect fail "a relative Markdown link" \
  "docs/$good.md:3: names ../$gone.md, which is not in the repository"

make_tree
upper=DESIGN
echo "# as ${upper}.md says" >> "$work/tree/src/a.cpp" && git -C "$work/tree" add -A
expect fail "a document named alone in capitals" \
  "src/a.cpp:3: names $upper.md, which is not in the repository"

[ $failures -eq 0 ] && echo "the check catches every dangling reference tried"
exit $((failures > 0))

#!/usr/bin/env bash
# Checks that every document a file of the project names is in the project, so that each "see
# docs/design.md section N" in a comment can be followed from a clone.
#
# Scanned: the tracked text files (git ls-files), except the data under docs/figures/, .json data
# files and binary files. Taken as naming a document:
#   - a path to a Markdown file whose first folder is a top-level folder of the repository, or
#     that starts with ./ or ../ (hil/README.md, docs/weights-format.md);
#   - a Markdown file named alone in capitals (README.md);
#   - a path under docs/ (docs/figures/reduced/);
#   - in a Markdown file, the target of a relative link or image, [text](TARGET), with any #anchor
#     cut off.
# A path is looked up from the repository root and, failing that, from the referring file's
# folder; a link target from the referring file's folder alone (from the root when it starts with
# /), as a Markdown viewer resolves it. Anything outside the repository does not count.
# Not taken as documents: absolute paths and URLs, and names in lower case alone or under a folder
# the repository does not have (muscles.md, DIR/summary.md): files the programs write.
#
# Prints "FILE:LINE: names DOC, which is not in the repository" for each dangling reference and
# exits 1 when there is one; exits 0 when there is none, and 77 (skipped) when SOURCE_DIR is not
# a git work tree.
# Usage: check_document_references.sh SOURCE_DIR
set -u
export LC_ALL=C
source_dir=${1:?usage: check_document_references.sh SOURCE_DIR}
root=$(cd "$source_dir" && pwd -P) || exit 2
if ! git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "SKIPPED: $root is not a git work tree (the check reads git ls-files)"
  exit 77
fi
root=$(git -C "$root" rev-parse --show-toplevel)

# The files to scan, and the repository's top-level folders.
files=()
declare -A top_level_folders=()
while IFS= read -r -d '' file; do
  [[ $file == */* ]] && top_level_folders[${file%%/*}]=1
  case $file in
    docs/figures/* | *.json) continue ;;
  esac
  [ -f "$root/$file" ] && files+=("$file")
done < <(git -C "$root" ls-files -z)

# exists_in_repository BASE PATH: PATH, taken from folder BASE (absolute), is a file or folder
# inside the repository (a glob: matches one).
exists_in_repository() {
  local candidate=$1/$2 resolved
  if [[ $2 == *'*'* ]]; then
    compgen -G "$candidate" >/dev/null
    return
  fi
  resolved=$(realpath -m -- "$candidate")
  [[ $resolved == "$root" || $resolved == "$root"/* ]] && [ -e "$resolved" ]
}

# names_a_document TOKEN: whether a path found in the text is one this check follows.
names_a_document() {
  local token=$1 first
  [[ $token == /* || $token == '~'* ]] && return 1  # absolute, or the tail of a URL
  if [[ $token == */* ]]; then
    first=${token%%/*}
    [[ $first == . || $first == .. || -n ${top_level_folders[$first]+set} ]] || return 1
    [[ $token == *.md || $token =~ (^|/)docs/ ]]
  else
    [[ $token =~ ^[A-Z][A-Z0-9_-]*\.md$ ]]
  fi
}

dangling=()
report() {  # report FILE LINE DOC
  dangling+=("$1:$2: names $3, which is not in the repository")
}

# Paths in any text: Markdown files and paths under docs/.
path_pattern='[A-Za-z0-9_.~/-]*([A-Za-z0-9_-]\.md\b|docs/[A-Za-z0-9_.~/*-]*)'
while IFS= read -r match; do
  file=${match%%:*}
  rest=${match#*:}
  line=${rest%%:*}
  token=${rest#*:}
  while [[ $token == *. ]]; do token=${token%.}; done  # a full stop ends the sentence
  names_a_document "$token" || continue
  exists_in_repository "$root" "$token" && continue
  exists_in_repository "$root/$(dirname -- "$file")" "$token" && continue
  report "$file" "$line" "$token"
done < <(cd "$root" && printf '%s\0' "${files[@]}" |
           xargs -0 grep -IHnoE "$path_pattern" -- 2>/dev/null)

# Link and image targets in Markdown files.
markdown_files=()
for file in "${files[@]}"; do
  [[ $file == *.md ]] && markdown_files+=("$file")
done
if [ ${#markdown_files[@]} -gt 0 ]; then
  while IFS= read -r match; do
    file=${match%%:*}
    rest=${match#*:}
    line=${rest%%:*}
    target=${rest#*:}
    target=${target#](}
    target=${target%)}
    target=${target%%#*}
    [ -n "$target" ] || continue  # an anchor in the same page
    [[ $target == *:* ]] && continue  # a URL: https:, mailto:, ...
    if [[ $target == /* ]]; then
      exists_in_repository "$root" "${target#/}" && continue
    else
      exists_in_repository "$root/$(dirname -- "$file")" "$target" && continue
    fi
    report "$file" "$line" "$target"
  done < <(cd "$root" && printf '%s\0' "${markdown_files[@]}" |
             xargs -0 grep -IHnoE '\]\([^)[:space:]]+\)' -- 2>/dev/null)
fi

if [ ${#dangling[@]} -gt 0 ]; then
  printf '%s\n' "${dangling[@]}" | sort -t: -k1,1 -k2,2n -u
  exit 1
fi
echo "every document named is in the repository"
exit 0

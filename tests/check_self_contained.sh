#!/usr/bin/env bash
# The repository documents and builds itself: no tracked file may name a path outside it.
#
#   bash tests/check_self_contained.sh REPO_ROOT
#
# Scans every tracked text file (git ls-files; binary files are skipped) for
#   - the sibling folders of a checkout that once held the specification and the recorded
#     scenarios: ../shared (and ../spec, ../paper, ../scenarios, ../notes);
#   - machine-specific absolute paths: the work, home, root and temporary directories (the
#     pattern `forbidden` below spells them);
#   - any other absolute path, except under the two system trees the project really uses:
#     /usr (#!/usr/bin/env shebangs, /usr/bin/python3 for the plots, the -I/usr/include/eigen3
#     fallback of firmware/host_reference.sh) and /dev (redirections to /dev/null).
#     /bin, /etc, /proc and the rest are not used, so they are not allowed either;
#   - a Markdown document named by a file name that no tracked file has (ALGORITHM.md or
#     SCENARIOS.md, say: documents that live somewhere else). "design.md", "docs/design.md" and
#     "README.md" pass because the repository has them.
# A tracked symbolic link whose target is absolute or leaves the repository is reported too.
#
# Exit status: 0 when nothing is found; 1 with one "file:line: text" per offending line (or
# "file: symlink -> target"); 2 for bad usage. This file is not scanned: it has to spell the
# patterns out.
set -uo pipefail

if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: $0 REPO_ROOT" >&2
  exit 2
fi
root="$(cd "$1" && pwd -P)" || exit 2
cd "$root" || exit 2
if ! git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  echo "$0: $root is not a git work tree" >&2
  exit 2
fi

self="tests/check_self_contained.sh"

# Paths outside the checkout, wherever they appear on a line.
forbidden='\.\./(shared|spec|paper|scenarios|notes)([^A-Za-z0-9_-]|$)|/(work|home|root|tmp)/'
# An absolute path: a slash that starts a token (line start, blank, quote, bracket, =, :, ...,
# or a -I / -L compiler flag), then a name and another slash. A slash after a word character,
# a dot, ')' or '}' is inside a relative path, an expansion or a URL, or is a division.
absolute='(^|[^A-Za-z0-9_.}/)$*-]|-[IL])/[A-Za-z_][A-Za-z0-9_.+-]*/'
allowed='^/(usr|dev)/'
# A Markdown document's name (checked against the tracked *.md files).
document='[A-Za-z0-9_./-]*[A-Za-z0-9_-]\.md([^A-Za-z0-9_]|$)'

files=()
links=()
while IFS= read -r -d '' f; do
  [ "$f" = "$self" ] && continue
  if [ -L "$f" ]; then
    links+=("$f")
  elif [ -f "$f" ]; then  # skips submodules and files deleted in the work tree
    files+=("$f")
  fi
done < <(git ls-files -z)
documents="$(git ls-files -- '*.md')"

report=""
if [ ${#files[@]} -gt 0 ]; then
  # -I: binary files never match. Each candidate line is then tested match by match, so a line
  # with an allowed path and a forbidden one is still reported. The patterns reach awk through
  # the environment (-v would process their backslashes).
  report="$(printf '%s\0' "${files[@]}" |
    xargs -0 grep -nIHE -e "$forbidden" -e "$absolute" -e "$document" -- 2> /dev/null |
    FORBIDDEN="$forbidden" ABSOLUTE="$absolute" ALLOWED="$allowed" DOCUMENT="$document" \
    DOCUMENTS="$documents" awk '
      BEGIN {
        n = split(ENVIRON["DOCUMENTS"], tracked, "\n")
        for (i = 1; i <= n; ++i) {
          path[tracked[i]] = 1
          base = tracked[i]
          sub(/.*\//, "", base)
          name[base] = 1
        }
      }
      # A document name is known when it is a tracked path, the end of one ("sidestep/x.md"
      # for "lib/sidestep/x.md"), or a tracked file name.
      function known(doc,    p) {
        sub(/^(\.\/)+/, "", doc)
        if (doc in path) return 1
        if (doc !~ /\//) return doc in name
        for (p in path)
          if (length(p) > length(doc) && substr(p, length(p) - length(doc)) == "/" doc) return 1
        return 0
      }
      {
        # file:line:text (tracked paths with a colon are not expected)
        split($0, part, ":")
        text = substr($0, length(part[1]) + length(part[2]) + 3)
        bad = (text ~ ENVIRON["FORBIDDEN"])
        rest = text
        while (!bad && match(rest, ENVIRON["ABSOLUTE"])) {
          hit = substr(rest, RSTART, RLENGTH)
          sub(/^[^\/]*/, "", hit)  # what came before the first slash
          if (hit !~ ENVIRON["ALLOWED"]) bad = 1
          # Go on after this path; the x keeps ^ from matching in the middle of the line.
          rest = "x" substr(rest, RSTART + RLENGTH)
        }
        rest = text
        while (!bad && match(rest, ENVIRON["DOCUMENT"])) {
          doc = substr(rest, RSTART, RLENGTH)
          sub(/[^A-Za-z0-9_]$/, "", doc)  # the character after ".md", if any
          if (doc !~ /^\/\// && !known(doc)) bad = 1  # "//host/x.md" is the tail of a URL
          rest = substr(rest, RSTART + RLENGTH)
        }
        if (bad) print
      }')"
fi
for f in ${links[@]+"${links[@]}"}; do
  target="$(readlink "$f")"
  case "$target" in
    /*) report+=$'\n'"$f: symlink -> $target" ;;
    *)
      resolved="$(realpath -m "$(dirname "$f")/$target")"
      case "$resolved/" in
        "$root"/*) ;;
        *) report+=$'\n'"$f: symlink -> $target (outside the repository)" ;;
      esac ;;
  esac
done

report="$(printf '%s\n' "$report" | sed '/^$/d')"
if [ -n "$report" ]; then
  echo "Tracked files that name a path outside the repository:"
  printf '%s\n' "$report"
  exit 1
fi
echo "OK: no tracked file names a path outside the repository" \
  "($(( ${#files[@]} + ${#links[@]} )) files checked)."
exit 0

#!/usr/bin/env bash
# Every malformed scene in tests/bad_scenes is refused: exit code 2, one message line that
# names the file and line and carries the fragment expected.tsv lists, and no results folder.
# Usage: test_bad_scenes.sh IKSPH_BINARY SOURCE_DIR
set -u
iksph=$(realpath "$1")
dir=$2/tests/bad_scenes
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0 count=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

while IFS=$'\t' read -r file fragment; do
  case $file in '#'* | '') continue ;; esac
  count=$((count + 1))
  [ -f "$dir/$file" ] || { fail "$file is listed but missing"; continue; }
  # Run from the folder so that the message's file name is the bare one.
  (cd "$dir" && "$iksph" run "$file" --out "$work/out" --quiet --no-figures) \
    > "$work/stdout" 2> "$work/stderr"
  rc=$?
  [ $rc -eq 2 ] || fail "$file: exit $rc, expected 2"
  [ "$(wc -l < "$work/stderr")" -eq 1 ] || fail "$file: expected one message line, got: $(cat "$work/stderr")"
  grep -q -- "^iksph: $file:[0-9][0-9]*: " "$work/stderr" || fail "$file: no file:line in: $(cat "$work/stderr")"
  grep -q -F -- "$fragment" "$work/stderr" || fail "$file: message lacks '$fragment': $(cat "$work/stderr")"
  [ -s "$work/stdout" ] && fail "$file: wrote to stdout: $(cat "$work/stdout")"
  [ -e "$work/out" ] && { fail "$file: wrote a results folder"; rm -rf "$work/out"; }
done < "$dir/expected.tsv"

# Every file in the folder is listed, so none is silently skipped.
for f in "$dir"/*.toml; do
  grep -q "^$(basename "$f")"$'\t' "$dir/expected.tsv" || fail "$(basename "$f") is not in expected.tsv"
done
[ $count -ge 25 ] || fail "only $count malformed scenes"
if [ $failures -eq 0 ]; then echo "bad scenes: all $count refused as expected"; else exit 1; fi

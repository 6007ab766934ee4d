#!/usr/bin/env bash
# --version and --help of each executable: --version prints "<name> VERSION" and exits 0; --help
# exits 0 with "<name>: <usage>" first, the tool's own flags, no glog/gflags flags and no absolute
# source path; --helpfull still lists every flag (glog's too) and exits 0.
#   help_version.sh VERSION EXECUTABLE...
set -uo pipefail
version="$1"
shift
failures=0
fail() {
  echo "FAIL $*"
  failures=$((failures + 1))
}
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
for exe in "$@"; do
  name="$(basename "$exe")"
  "$exe" --version >"$out" 2>&1
  code=$?
  [[ $code -eq 0 ]] || fail "$name --version: exit code $code"
  [[ "$(cat "$out")" == "$name $version" ]] || fail "$name --version printed '$(cat "$out")'"

  "$exe" --help >"$out" 2>&1
  code=$?
  [[ $code -eq 0 ]] || fail "$name --help: exit code $code"
  head -n 1 "$out" | grep -q "^$name: " || fail "$name --help: first line '$(head -n 1 "$out")'"
  grep -q -- "-logtostderr" "$out" && fail "$name --help lists glog's flags"
  grep -Eq "(^|[[:space:](\"'])/[^[:space:]]*\.(cc|h)([^[:alnum:]]|$)" "$out" &&
    fail "$name --help shows an absolute source path: $(grep -E '/[^[:space:]]*\.(cc|h)' "$out" | head -n 1)"
  [[ $(grep -c "^    -" "$out") -ge 2 ]] || fail "$name --help lists no flags"

  "$exe" --helpfull >"$out" 2>&1
  code=$?
  [[ $code -eq 0 ]] || fail "$name --helpfull: exit code $code"
  grep -q -- "-logtostderr" "$out" || fail "$name --helpfull does not list glog's flags"
done
[[ $failures -eq 0 ]] && echo "ok: $# executables"
exit $((failures > 0))

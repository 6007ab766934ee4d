#!/usr/bin/env bash
# Runs a command-line tool on bad input and passes when it exits non-zero with a message on
# stderr matching the given extended regex.
#   expect_failure.sh REGEX TOOL [ARGS...]
set -u
pattern="$1"
shift
stderr_file="$(mktemp)"
trap 'rm -f "$stderr_file"' EXIT
"$@" > /dev/null 2> "$stderr_file"
code=$?
if [[ $code -eq 0 ]]; then
  echo "expected a failure, got exit code 0: $*"
  exit 1
fi
if ! grep -Eq -- "$pattern" "$stderr_file"; then
  echo "exit code $code, but stderr does not match '$pattern':"
  cat "$stderr_file"
  exit 1
fi
exit 0

#!/usr/bin/env bash
# Installs the Debian packages given as arguments that are not installed yet.
#
#   scripts/ensure_packages.sh cmake g++ libceres-dev ...
#
# A package counts as present when `dpkg-query` reports it "installed", so a machine that has
# them all does no apt work at all (no `apt-get update`, no network). As root the missing ones
# are installed with apt-get (`apt-get update` once first); otherwise the exact `sudo` command
# is printed and the script exits non-zero.
set -euo pipefail

missing=()
for package in "$@"; do
  if [[ "$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)" != installed ]]; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

if [[ "$(id -u)" -ne 0 ]]; then
  echo "cairn: missing Debian packages: ${missing[*]}" >&2
  echo "cairn: not root, so not installing them; run:" >&2
  echo "sudo apt-get install -y ${missing[*]}" >&2
  echo "cairn: (after 'sudo apt-get update' if apt cannot find them), then run this again." >&2
  exit 1
fi

echo "cairn: installing missing Debian packages: ${missing[*]}"
apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}"

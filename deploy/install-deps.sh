#!/bin/sh
# Installs every Debian 12 package PBI needs (deploy/debian-packages.txt), then the npm
# projects of the tree (npm ci where a package-lock.json is). Run as root.
# Idempotent, and silent when everything is already installed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
# A line is "package" or "package:command": the second is satisfied by the command being
# on PATH from elsewhere (e.g. npm bundled with a Node.js that did not come from Debian).
wanted=$(grep -v '^[[:space:]]*\(#\|$\)' "$here/debian-packages.txt")
missing=""
for entry in $wanted; do
  p=${entry%%:*}
  cmd=${entry#*:}
  if [ "$cmd" != "$entry" ] && command -v "$cmd" >/dev/null 2>&1; then
    continue
  fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
install_npm_projects() {
  # npm projects in the tree (the GUI, test readers): npm ci when the lock file changed
  # since the last install, recorded as the lock's checksum inside node_modules.
  for lock in $(cd "$here/.." && { git ls-files '*package-lock.json' 2>/dev/null ||
      find . -name package-lock.json -not -path '*/node_modules/*'; }); do
    dir=$(dirname "$here/../$lock")
    stamp="$dir/node_modules/.pbi-lock-sha256"
    sum=$(sha256sum "$dir/package-lock.json" | cut -d' ' -f1)
    [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$sum" ] && continue
    echo "install-deps.sh: npm ci in ${dir#$here/../}" >&2
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error >/dev/null) || {
      echo "install-deps.sh: npm ci failed in ${dir#$here/../}" >&2; exit 1; }
    echo "$sum" > "$stamp"
  done
}
if [ -z "$missing" ]; then install_npm_projects; exit 0; fi
if [ "$(id -u)" != 0 ]; then
  echo "install-deps.sh: missing packages:$missing; run as root to install them" >&2
  exit 1
fi
echo "install-deps.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends $missing >/dev/null
install_npm_projects

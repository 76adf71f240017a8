#!/bin/sh
# Installs every Debian 12 package PBI needs (deploy/debian-packages.txt). Run as root.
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
[ -z "$missing" ] && exit 0
if [ "$(id -u)" != 0 ]; then
  echo "install-deps.sh: missing packages:$missing; run as root to install them" >&2
  exit 1
fi
echo "install-deps.sh: installing$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends $missing >/dev/null

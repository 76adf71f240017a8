#!/bin/sh
# Prints the Debian packages that own the shared libraries the executables in DIR link
# (what the runtime image must install), one per line. Run in the build stage.
set -eu
for exe in "$1"/*; do
  ldd "$exe" 2>/dev/null | awk '/=> \//{print $3}'
done | sort -u | while read -r lib; do
  real=$(readlink -f "$lib")
  # Debian 12 has a merged /usr: a library may be registered under /usr/lib or /lib.
  dpkg -S "$real" 2>/dev/null || dpkg -S "/usr$real" 2>/dev/null || dpkg -S "${real#/usr}" 2>/dev/null || true
done | cut -d: -f1 | sort -u

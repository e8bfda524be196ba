#!/usr/bin/env bash
# Fetches CGAL's mesh data (Debian's libcgal-demo package, data/meshes/*) into data/cgal/ without root:
# apt-get download + dpkg -x. Idempotent: does nothing when data/cgal/bunny00.off is already there.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
dest="$here/cgal"
if [[ -f "$dest/bunny00.off" && -f "$dest/degtri_sliding.off" ]]; then
  exit 0
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1) || {
  echo "fetch_meshes: 'apt-get download libcgal-demo' failed (run 'apt-get update' first?)" >&2
  exit 1
}
dpkg -x "$work"/libcgal-demo_*.deb "$work/x"
mkdir -p "$work/data"
tar -xzf "$work/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work/data" data/meshes
mkdir -p "$dest.tmp"
cp "$work"/data/data/meshes/* "$dest.tmp"/
rm -rf "$dest"
mv "$dest.tmp" "$dest"
echo "fetch_meshes: $(ls "$dest" | wc -l) CGAL meshes in $dest"

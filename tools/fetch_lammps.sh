#!/usr/bin/env bash
# Fetch, verify and unpack the default LAMMPS source (Debian trixie's `lammps` source package,
# upstream "4 Feb 2025") through apt, the package archive this machine is configured for.
#
#   tools/fetch_lammps.sh [DEST_DIR]      prints the unpacked source path on its last line
#
# The tarball is cached in ${SPH_HYPDIFF_CACHE:-$HOME/.cache/sph-hypdiff} so that clean rebuilds do not
# download again. No host name is written here: the archive URI is read from the machine's own apt
# sources, and only the suite (trixie) is changed.
set -euo pipefail

VERSION="20250204+dfsg.1-2"
TARBALL="lammps_20250204+dfsg.1.orig.tar.xz"
SHA256="3671165bd52fad36734e0a9136c5bc5ecb225e03988f8c89aa13366a8b53b1c7"
TOPDIR="lammps-4Feb2025"

CACHE="${SPH_HYPDIFF_CACHE:-$HOME/.cache/sph-hypdiff}"
DEST="${1:-$CACHE}"
mkdir -p "$CACHE" "$DEST"

verify() { echo "$SHA256  $1" | sha256sum -c --status; }

if [ ! -f "$CACHE/$TARBALL" ] || ! verify "$CACHE/$TARBALL"; then
  rm -f "$CACHE/$TARBALL"
  # the archive URI of the machine's main Debian source (deb822 or one-line format)
  uri=""
  if [ -f /etc/apt/sources.list.d/debian.sources ]; then
    uri=$(awk '/^URIs:/{print $2; exit}' /etc/apt/sources.list.d/debian.sources)
  fi
  if [ -z "$uri" ] && [ -f /etc/apt/sources.list ]; then
    uri=$(awk '$1=="deb"{for(i=2;i<=NF;i++) if($i ~ /^[a-z]+:\/\//){print $i; exit}}' /etc/apt/sources.list)
  fi
  [ -n "$uri" ] || { echo "fetch_lammps: no Debian archive URI found in the apt sources" >&2; exit 1; }
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  mkdir -p "$work/parts" "$work/lists/partial" "$work/archives/partial"
  keyring=/usr/share/keyrings/debian-archive-keyring.gpg
  cat > "$work/parts/trixie-src.sources" <<SRC
Types: deb-src
URIs: $uri
Suites: trixie
Components: main
Signed-By: $keyring
SRC
  opts=(-o Dir::Etc::SourceList=/dev/null -o Dir::Etc::SourceParts="$work/parts"
        -o Dir::State::Lists="$work/lists" -o Dir::Cache::Archives="$work/archives"
        -o APT::Sandbox::User=root)
  apt-get "${opts[@]}" -qq update >&2
  # Only the orig tarball is needed; fetch it alone from the URI apt prints (the .dsc may 404).
  turl=$(apt-get "${opts[@]}" source --print-uris "lammps=$VERSION" 2>/dev/null \
         | awk -v t="$TARBALL" 'index($0, t){gsub("\047","",$1); print $1; exit}')
  [ -n "$turl" ] || { echo "fetch_lammps: apt did not list $TARBALL" >&2; exit 1; }
  if command -v curl >/dev/null; then curl -fsSL -o "$work/$TARBALL" "$turl"
  else wget -q -O "$work/$TARBALL" "$turl"; fi
  verify "$work/$TARBALL" || { echo "fetch_lammps: checksum mismatch for $TARBALL" >&2; exit 1; }
  mv "$work/$TARBALL" "$CACHE/$TARBALL"
fi

if [ ! -f "$DEST/$TOPDIR/cmake/CMakeLists.txt" ]; then
  tar -C "$DEST" -xJf "$CACHE/$TARBALL"
fi
echo "$DEST/$TOPDIR"

#!/usr/bin/env bash
# A Debian root holding Debian's paraview and its pvpython (python3-paraview), for the real-client check (make paraview-test).
#   paraview_root.sh SUITE ROOT      (as root; SUITE: bookworm = ParaView 5.11, trixie = ParaView 5.13)
# Debian's paraview cannot share a system with libvtk9-dev (apt removes libvtk9-dev and python3-vtk9 to
# install it), so it lives in its own root made by debootstrap from Debian's archive. A root that already
# has pvpython is reused: the check's cache between runs on one machine.
set -euo pipefail
suite=$1 root=$2
mirror=${DEBIAN_MIRROR:-http://deb.debian.org/debian}
if [ -x "$root/usr/bin/pvpython" ]; then
  echo "paraview root $root: cached ($(chroot "$root" dpkg-query -W -f='${Version}' paraview))"
  exit 0
fi
[ "$(id -u)" -eq 0 ] || { echo "paraview_root.sh: debootstrap and chroot need root" >&2; exit 1; }
command -v debootstrap >/dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends debootstrap
rm -rf "$root.partial"
mkdir -p "$(dirname "$root")"
debootstrap --variant=minbase "$suite" "$root.partial" "$mirror"
# Current security updates: the expat of a current Debian is what the check is about.
echo "deb ${mirror%/debian}/debian-security $suite-security main" >> "$root.partial/etc/apt/sources.list"
chroot "$root.partial" apt-get update
DEBIAN_FRONTEND=noninteractive chroot "$root.partial" apt-get install -y --no-install-recommends paraview python3-paraview
chroot "$root.partial" apt-get clean
mv "$root.partial" "$root"
echo "paraview root $root: $(chroot "$root" dpkg-query -W -f='${Version}' paraview), expat $(chroot "$root" dpkg-query -W -f='${Version}' 'libexpat1')"

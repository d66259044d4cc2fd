#!/usr/bin/env bash
# A Debian 13 (trixie) chroot with Blender 4.3 and Python 3.13, for building
# the module for that Python and running the Blender tests there.
#
#   tools/chroot.sh create        debootstrap it (once; ~2 minutes) and install the packages
#   tools/chroot.sh run CMD ...   run CMD inside, in the current directory
#
# The directory above the repository (which holds the repository and shared/)
# is bind-mounted at the same path inside, so paths are the same on both
# sides. Mounts live in a private mount namespace (unshare) and vanish when
# the command ends, even if it is killed.
set -euo pipefail

ROOT=${SURFVOL_CHROOT:-/var/lib/surfvol/trixie}
MIRROR=${SURFVOL_DEBIAN_MIRROR:-http://deb.debian.org/debian}
PACKAGES="blender python3-numpy python3-pytest python3-dev cmake g++ make pybind11-dev libeigen3-dev
libopenmesh-dev libtbb-dev nlohmann-json3-dev libgtest-dev libcgal-dev xvfb xauth libgl1-mesa-dri poppler-utils valgrind
zlib1g-dev libopenvdb-dev"
STAMP="$ROOT/.surfvol-packages"
REPO=$(cd "$(dirname "$0")/.." && pwd)
SHARE=$(dirname "$REPO")

as_root() { if [ "$(id -u)" -eq 0 ]; then "$@"; else sudo "$@"; fi; }

in_root() {  # in_root CMD...: run CMD inside the chroot with the mounts
  as_root unshare --mount --propagation private /bin/bash -c '
    set -e
    root=$1; share=$2; cwd=$3; shift 3
    mount -t proc proc "$root/proc"
    mount --rbind /dev "$root/dev"
    mount -t tmpfs tmpfs "$root/tmp"
    mkdir -p "$root$share"
    mount --bind "$share" "$root$share"
    exec chroot "$root" /usr/bin/env -i HOME=/root PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin \
      LANG=C.UTF-8 CI="${CI:-}" /bin/bash -c "cd \"\$0\" && exec \"\$@\"" "$cwd" "$@"
  ' surfvol-chroot "$ROOT" "$SHARE" "$PWD" "$@"
}

create() {
  if [ -f "$STAMP" ] && [ "$(cat "$STAMP")" = "$PACKAGES" ]; then
    echo "chroot: $ROOT is ready"
    return
  fi
  if [ ! -x "$ROOT/usr/bin/apt-get" ]; then
    # Build beside the target and move it in place at the end, so that an
    # interrupted debootstrap never leaves a half-made root behind.
    as_root rm -rf "$ROOT.partial"
    as_root mkdir -p "$(dirname "$ROOT")"
    echo "chroot: debootstrap trixie into $ROOT"
    as_root debootstrap --variant=minbase trixie "$ROOT.partial" "$MIRROR" > /tmp/surfvol-debootstrap.log 2>&1 ||
      { tail -20 /tmp/surfvol-debootstrap.log; exit 1; }
    as_root ln -sf /proc/self/mounts "$ROOT.partial/etc/mtab"  # Blender asks for the mounted file systems
    as_root rm -rf "$ROOT"
    as_root mv "$ROOT.partial" "$ROOT"
  fi
  echo "chroot: installing packages"
  # shellcheck disable=SC2086
  in_root /bin/sh -c "apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $(echo $PACKAGES)" \
    > /tmp/surfvol-chroot-apt.log 2>&1 || { tail -20 /tmp/surfvol-chroot-apt.log; exit 1; }
  echo "$PACKAGES" | as_root tee "$STAMP" > /dev/null
  echo "chroot: $(in_root blender --version 2>/dev/null | head -1), $(in_root python3 --version)"
}

case "${1:-}" in
  create) create ;;
  run) shift; [ -f "$STAMP" ] || { echo "chroot: not created yet, run: $0 create" >&2; exit 1; }; in_root "$@" ;;
  *) echo "usage: $0 create | run CMD ..." >&2; exit 2 ;;
esac

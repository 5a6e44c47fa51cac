#!/usr/bin/env bash
# Makes the arm64 sysroot the cross build compiles and links against, and qemu runs its tests in:
# Debian bookworm's arm64 packages, unpacked with mmdebstrap (no maintainer scripts run, nothing
# executed for the target). Usage: make-sysroot.sh SYSROOT PACKAGE...
# Done in a temporary folder and moved into place, so that a download cut short leaves no half
# sysroot that later builds would take for whole.
set -euo pipefail
sysroot=$1
shift
# What the stamp holds: this script's format (raise it when the sysroot it makes changes) and the
# packages.
stamp="format 2: $*"
if [ -f "$sysroot/.blindnav-sysroot" ] && [ "$(cat "$sysroot/.blindnav-sysroot")" = "$stamp" ]; then
    echo "cross-deps: the arm64 sysroot $sysroot is up to date"
    exit 0
fi
tmp="$sysroot.tmp"
rm -rf "$tmp"
echo "cross-deps: unpacking $# arm64 packages and their dependencies into $sysroot (about a minute)"
include=$(echo "$*" | tr ' ' ',')
mmdebstrap --quiet --arch=arm64 --variant=extract --include="$include" bookworm "$tmp" \
    "deb http://deb.debian.org/debian bookworm main" \
    "deb http://deb.debian.org/debian bookworm-updates main" \
    "deb http://deb.debian.org/debian-security bookworm-security main"
# What update-alternatives would have made on the target: the reference BLAS and LAPACK under
# their generic names (Ceres's SuiteSparse needs them to link).
lib="$tmp/usr/lib/aarch64-linux-gnu"
for name in blas lapack; do
    for f in "$lib/$name"/lib"$name".so*; do
        [ -e "$f" ] && ln -sfn "$name/$(basename "$f")" "$lib/$(basename "$f")"
    done
done
# Absolute symbolic links (libz.so -> /lib/aarch64-linux-gnu/libz.so.1.2.13) point into this
# machine, not the sysroot: made relative, or the linker misses them (CMake then took libz.a).
find "$tmp" -type l -lname '/*' | while read -r link; do
    target=$(readlink "$link")
    ln -sfn "$(realpath -m --relative-to="$(dirname "$link")" "$tmp$target")" "$link"
done
echo "$stamp" > "$tmp/.blindnav-sysroot"
rm -rf "$sysroot"
mv "$tmp" "$sysroot"
echo "cross-deps: arm64 sysroot ready ($(du -sh "$sysroot" | cut -f1))"

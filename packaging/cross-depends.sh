#!/usr/bin/env bash
# Prints the Depends of the arm64 package: the amd64 package's, which dpkg-shlibdeps computed from
# the libraries it links (the sysroot's arm64 libraries are not in a dpkg database it can read).
# That holds only if both builds link the same libraries: the NEEDED entries of every shipped ELF
# file are compared, and a difference is an error.
# Usage: cross-depends.sh NATIVE.deb CROSS_BUILD_DIR
set -euo pipefail
native_deb=$1
cross_build=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dpkg-deb -x "$native_deb" "$work/native"
needed() {  # objdump, then ELF files: their NEEDED sonames, sorted, once each
    local objdump=$1
    shift
    # The dynamic loader is named on aarch64 and not on x86-64; it is libc6's either way.
    for f in "$@"; do "$objdump" -p "$f" | awk '$1 == "NEEDED" && $2 !~ /^ld-linux/ {print $2}'; done | sort -u
}
native=$(needed objdump "$work/native/usr/bin/blindnavd" "$work/native/usr/bin/blindnav" \
    "$work/native/usr/lib/blindnav/libblindnav_opencv_media.so")
cross=$(needed aarch64-linux-gnu-objdump "$cross_build/daemon/blindnavd" "$cross_build/tools/cli/blindnav" \
    "$cross_build/core/io/libblindnav_opencv_media.so")
if [ "$native" != "$cross" ]; then
    echo "cross-depends: the two builds link different libraries:" >&2
    diff <(echo "$native") <(echo "$cross") >&2 || true
    exit 1
fi
dpkg-deb -f "$native_deb" Depends

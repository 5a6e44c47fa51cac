#!/usr/bin/env bash
# The Debian package (cmake/Package.cmake), made from this build and unpacked into a root of its own
# (dpkg-deb -x: nothing installed on this machine): every file where Debian expects it, with its
# mode; the control data (dependencies from the shared libraries, the conffile, the maintainer
# scripts); the installed daemon checking the installed config; the postinst run against stubs of
# the system's tools, so that it creates the user and enables the service without starting it here.
# Usage: test_deb.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cpack --config "$build/CPackConfig.cmake" -G DEB -B "$work/out" > "$work/cpack.log" 2>&1 ||
    { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/out/blindnav_*.deb)
root="$work/root"
dpkg-deb -x "$deb" "$root"
dpkg-deb -e "$deb" "$work/control"

# Every file, with its mode; nothing else.
expected="644 etc/blindnav/blindnavd.yaml
644 lib/systemd/system/blindnav-usb@.service
644 lib/systemd/system/blindnavd.service
644 lib/udev/rules.d/70-blindnav.rules
755 usr/bin/blindnav
755 usr/bin/blindnavd
644 usr/lib/blindnav/libblindnav_opencv_media.so
644 usr/lib/sysusers.d/blindnav.conf
755 usr/share/blindnav/models/fetch_model.sh
644 usr/share/blindnav/models/manifest.json
644 usr/share/doc/blindnav/README.Debian
644 usr/share/doc/blindnav/README.md
644 usr/share/doc/blindnav/changelog.gz
644 usr/share/doc/blindnav/copyright
644 usr/share/lintian/overrides/blindnav"
actual=$(cd "$root" && find . -type f -printf '%m %P\n' | LC_ALL=C sort -k2)
[ "$actual" = "$expected" ] || fail "files differ:
$(diff <(echo "$expected") <(echo "$actual"))"
# The programs are stripped and for this machine's architecture.
for f in usr/bin/blindnav usr/bin/blindnavd usr/lib/blindnav/libblindnav_opencv_media.so; do
    file "$root/$f" | grep -q "stripped" || fail "$f: no file(1) verdict"
    file "$root/$f" | grep -q "not stripped" && fail "$f is not stripped"
done
# The installed daemon's unit runs what was installed, with the installed config.
grep -q '^ExecStart=/usr/bin/blindnavd --config /etc/blindnav/blindnavd.yaml$' "$root/lib/systemd/system/blindnavd.service" ||
    fail "the unit does not start the installed daemon with the installed config"

# Control data.
control="$work/control/control"
grep -q '^Package: blindnav$' "$control" || fail "package name"
grep -q "^Architecture: $(dpkg --print-architecture)$" "$control" || fail "architecture"
depends=$(sed -n 's/^Depends: //p' "$control")
for dep in libc6 libstdc++6 libopencv-core406 libasound2 libgpiod2 libhidapi-hidraw0 libespeak-ng1 libsystemd0 espeak-ng-data systemd; do
    echo "$depends" | tr ',' '\n' | grep -q "^ *$dep\b" || fail "Depends lacks $dep: $depends"
done
[ "$(cat "$work/control/conffiles")" = "/etc/blindnav/blindnavd.yaml" ] || fail "conffiles"
for s in postinst prerm postrm; do
    [ "$(stat -c %a "$work/control/$s")" = 755 ] || fail "$s mode"
    sh -n "$work/control/$s" || fail "$s syntax"
done

# The installed daemon checks the installed config. Its paths are absolute (/etc/blindnav/...):
# a copy is pointed into the unpacked root. Without a calibration it says so.
config="$work/blindnavd.yaml"
sed "s|/etc/blindnav/|$root/etc/blindnav/|; s|/usr/share/blindnav/|$root/usr/share/blindnav/|; s|/var/lib/blindnav/|$work/state/|" \
    "$root/etc/blindnav/blindnavd.yaml" > "$config"
if out=$("$root/usr/bin/blindnavd" --check-config --config "$config" 2>&1); then
    fail "check-config accepted a config whose calibration is missing"
fi
echo "$out" | grep -q "camera.yaml" || fail "check-config did not name the missing calibration: $out"
cat > "$root/etc/blindnav/camera.yaml" <<'CAM'
%YAML:1.0
Camera.fx: 525.0
Camera.fy: 525.0
Camera.cx: 319.5
Camera.cy: 239.5
Camera.k1: 0.0
Camera.k2: 0.0
Camera.p1: 0.0
Camera.p2: 0.0
Camera.width: 640
Camera.height: 480
Camera.fps: 30.0
CAM
"$root/usr/bin/blindnavd" --check-config --config "$config" > "$work/check.log" 2>&1 ||
    { cat "$work/check.log"; fail "the installed daemon refused the installed config"; }
# The offline tool runs from where it was installed (its media plugin beside it in usr/lib).
"$root/usr/bin/blindnav" --help > /dev/null || fail "blindnav --help"

# The postinst, against stubs that log what they are asked.
stubs="$work/stubs"
mkdir -p "$stubs"
for tool in systemd-sysusers deb-systemd-helper deb-systemd-invoke systemctl udevadm; do
    printf '#!/bin/sh\necho "%s $*" >> "%s"\n' "$tool" "$work/calls" > "$stubs/$tool"
    chmod 755 "$stubs/$tool"
done
PATH="$stubs:$PATH" sh "$work/control/postinst" configure
grep -qx "systemd-sysusers blindnav.conf" "$work/calls" || fail "postinst did not create the user: $(cat "$work/calls")"
grep -qx "deb-systemd-helper enable blindnavd.service" "$work/calls" || fail "postinst did not enable the service"
if [ ! -d /run/systemd/system ]; then
    # No systemd running here (as in a chroot): enabled, not started.
    if grep -q "deb-systemd-invoke\|systemctl" "$work/calls"; then fail "postinst started it without systemd: $(cat "$work/calls")"; fi
fi
# Lintian (Debian's package checker): no tag but those packaging/lintian-overrides explains.
if command -v lintian > /dev/null; then
    tags=$(lintian --tag-display-limit 0 "$deb" 2>&1 | grep -v "running with root privileges" || true)
    [ -z "$tags" ] || fail "lintian: $tags"
else
    echo "lintian not installed: its check skipped (make deps installs it)"
fi
# What the device stores with it: the closure of its Depends, as apt would install it.
if ls /var/lib/apt/lists/*_Packages* > /dev/null 2>&1; then
    closure=$("$(dirname "$0")/../../packaging/closure-size.sh" "$deb") || fail "closure-size.sh failed"
    python3 - "$closure" <<'PY' || fail "closure-size.sh: $closure"
import json, sys
c = json.loads(sys.argv[1])
# OpenCV, Ceres, ALSA, espeak-ng and systemd with what they need: tens of packages, more than ours.
assert c["closure_packages"] >= 20 and c["closure_mb"] > c["own_mb"] > 1, c
PY
    echo "dependency closure: $closure"
else
    echo "no apt package lists on this machine: the dependency closure's size is not checked"
fi
echo "package $(basename "$deb"): $(echo "$expected" | wc -l) files, $(stat -c %s "$deb") bytes, installed size $(sed -n 's/^Installed-Size: //p' "$control") KiB; all checks passed"

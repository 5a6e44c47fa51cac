#!/usr/bin/env bash
# What installing a blindnav package costs a device's storage: the package's own installed size,
# and that of what apt installs with it on a system that has nothing yet (a simulated install
# against an empty dpkg status: apt's own choice among alternatives, no Recommends; what a base
# Debian already has, libc6 among them, is counted too), and the five largest. Sizes are apt's
# Installed-Size for the host's architecture: for an arm64 package they stand in for the arm64
# ones (this machine's apt has no arm64 lists). Prints one JSON line.
# usage: packaging/closure-size.sh PACKAGE.deb
set -euo pipefail
deb=${1:?usage: closure-size.sh PACKAGE.deb}
own_kb=$(dpkg-deb -f "$deb" Installed-Size)
# "libfoo (>= 1), bar | baz" -> libfoo bar
roots=$(dpkg-deb -f "$deb" Depends | tr ',' '\n' | sed 's/|.*//; s/(.*)//; s/:any//; s/ //g' | grep -v '^$')
empty=$(mktemp)
trap 'rm -f "$empty"' EXIT
packages=$(apt-get --simulate -o Dir::State::status="$empty" -o Debug::NoLocking=1 install \
    --no-install-recommends $roots 2>/dev/null | awk '/^Inst /{print $2}')
# One apt-cache call for all of them (one per package takes minutes).
apt-cache show --no-all-versions $packages |
    awk '/^Package:/{p=$2} /^Installed-Size:/{print $2, p}' |
    sort -rn |
    awk -v deb="$(basename "$deb")" -v own="$own_kb" '
        {total += $1; n++; if (n <= 5) top = top (n > 1 ? ", " : "") "\"" $2 "\": " sprintf("%.1f", $1 / 1024)}
        END {printf "{\"package\": \"%s\", \"own_mb\": %.1f, \"closure_packages\": %d, \"closure_mb\": %.1f, \"largest_mb\": {%s}}\n",
                    deb, own / 1024, n, total / 1024, top}'

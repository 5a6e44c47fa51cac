#!/bin/sh
# The service unit's hardening: systemd's own offline audit must rate it low exposure (<= 2.0 of 10).
# Skipped (77) where systemd-analyze is not installed.
set -eu
unit="$1/systemd/blindnavd.service"
if ! command -v systemd-analyze >/dev/null 2>&1; then
    echo "SKIP: systemd-analyze not installed"
    exit 77
fi
out=$(systemd-analyze security --offline=true "$unit" 2>&1) || true
score=$(printf '%s\n' "$out" | sed -n 's/.*Overall exposure level for blindnavd.service: \([0-9.]*\).*/\1/p')
if [ -z "$score" ]; then
    printf '%s\n' "$out"
    echo "FAIL: no exposure score"
    exit 1
fi
echo "blindnavd.service exposure $score"
awk -v s="$score" 'BEGIN { exit !(s <= 2.0) }' || { echo "FAIL: exposure $score above 2.0"; exit 1; }
# Type=notify with a watchdog, an unprivileged user and restart on failure, as the daemon relies on.
for line in Type=notify WatchdogSec= Restart=on-failure User=blindnav NoNewPrivileges=yes ProtectSystem=strict PrivateTmp=yes; do
    grep -q "^$line" "$unit" || { echo "FAIL: $unit lacks $line"; exit 1; }
done

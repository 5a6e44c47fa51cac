#!/bin/sh
# The main job on a built-in synthetic route: render the helper's walk and the blind user's walk
# (with a sideways excursion and obstacles), then run the daemon, blindnavd, through record, verify
# and navigate with scripted buttons, printing each cue as it is spoken and writing the audio that
# the earpiece would play to a WAV file.
# usage: run_demo.sh BUILD_DIR [ROUTE]
set -eu
build=$1
route=${2:-L}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
exe="$build/tools/cli/blindnav"
daemon="$build/daemon/blindnavd"
out="$build/demo"
rm -rf "$out"
mkdir -p "$out/usb"
out=$(cd "$out" && pwd)

echo "== 1/5 rendering the $route route twice (the helper's walk, the user's walk)"
"$exe" sim --route "$route" --seed 3 --out "$out/$route"

# The obstacle detector joins when the shared models are there (they are never in git).
models="${BLINDNAV_MODELS:-$root/../shared/models}"
detector="model: none"
if [ -d "$models/yolo-fastest-1.1-xl" ]; then
    detector="model: yolo-fastest-1.1-xl
  dir: $models/yolo-fastest-1.1-xl
  manifest: $root/models/manifest.json
  rate_hz: 5"
fi
cat > "$out/blindnavd.yaml" <<YAML
# The demo's daemon: the camera is a replay, the earpiece a WAV file, the motors in-process lines.
camera:
  source: replay
  calibration: $route/record/camera.yaml
  real_time: false
maps:
  store: maps
  usb_mount: usb
haptics:
  backend: in_process
audio:
  device: blindnav_demo
  alsa_config: |
    pcm.blindnav_demo { type file slave.pcm "null" file "$out/earpiece.wav" format "wav" }
detector:
  $detector
state_file: state.json
control_socket: control.sock
events_out: events.jsonl
YAML

echo "== 2/5 starting blindnavd (what the user hears is printed as 'cue ...')"
"$daemon" --config "$out/blindnavd.yaml" > "$out/daemon.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
( tail -f "$out/daemon.log" --pid=$pid | grep --line-buffered -E '^cue|blindnavd|refused|error' | sed -u 's/^/    /' ) &
ctl() { "$exe" control --socket "$out/control.sock" "$@"; }
for i in $(seq 1 100); do [ -S "$out/control.sock" ] && break; sleep 0.1; done

echo "== 3/5 record: the helper walks the route; a long press of the mode button stops and saves it"
ctl "action record" "replay $out/$route/record" wait "press mode long" sync
sleep 1
echo "== 4/5 verify: the user's walk is localized in the new map; a long press gives the verdict"
ctl "action verify" "replay $out/$route/navigate" wait "press mode long" sync
sleep 1
echo "== 5/5 navigate: the user's walk, guided; then 'repeat' (main button) and 'status' (long press)"
ctl "action navigate" "replay $out/$route/navigate" wait "press main" "press main long" "sleep 3"
ctl status > "$out/status.json"
ctl quit
wait $pid || true
trap - EXIT
sleep 0.3
echo "demo: done. Files in $out:"
echo "  earpiece.wav  what the earpiece played ($(( $(stat -c %s "$out/earpiece.wav") / 88200 )) s, stereo: cues come from the side to turn to)"
echo "  events.jsonl  every frame's guidance and every announcement; daemon.log the daemon's log"
echo "  maps/         the recorded route map ($(stat -c %s "$out/maps/route-1.map") bytes); status.json the daemon's counters"

#!/bin/sh
# The main job on a built-in synthetic route: render the helper's walk and the blind user's walk
# (with a sideways excursion and obstacles), build the route map from the first, verify the map with
# the second, then guide the second walk and show what the user would hear.
# usage: run_demo.sh BUILD_DIR [ROUTE]
set -eu
build=$1
route=${2:-L}
exe="$build/tools/cli/blindnav"
out="$build/demo"
rm -rf "$out"
mkdir -p "$out"
echo "== 1/4 rendering the $route route twice (helper's walk, user's walk)"
"$exe" sim --route "$route" --seed 3 --out "$out/$route"
echo "== 2/4 recording the route map from the helper's walk"
"$exe" record --camera "$out/$route/record/camera.yaml" --images "$out/$route/record" --map-out "$out/$route.map" \
    --traj-out "$out/record_traj.txt"
"$exe" eval ate --gt "$out/$route/record/groundtruth.txt" --est "$out/record_traj.txt" --plot "$out/record_top.png"
echo "== 3/4 verifying the map with the user's walk"
"$exe" verify --camera "$out/$route/navigate/camera.yaml" --map "$out/$route.map" --images "$out/$route/navigate" \
    --traj-out "$out/verify_traj.txt"
echo "== 4/4 guiding the user's walk"
detector=none
# The obstacle detector joins when the shared models are there (they are never in git).
if [ -d "$(dirname "$0")/../../../shared/models/yolo-fastest-1.1-xl" ] || [ -n "${BLINDNAV_MODELS:-}" ]; then detector=yolo-fastest-1.1-xl; fi
"$exe" navigate --camera "$out/$route/navigate/camera.yaml" --map "$out/$route.map" --images "$out/$route/navigate" \
    --events-out "$out/events.jsonl" --detector "$detector"
echo "demo: done; files in $out (events.jsonl: per-frame guidance and cues; record_top.png: the map against the truth)"

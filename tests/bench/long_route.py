"""The benchmarks' ~33 m route (about 810 frames at 30 fps each way), rendered once into BUILD/bench-daemon."""
import json, os, subprocess, sys

SCENE = {"name": "long", "route": [[0, 0], [0, 12], [9, 12], [9, 24]], "seed": 5,
         "walker": {"record_speed": 1.2, "navigate_speed": 1.2}}


def ensure_long_route(build, log):
    """Renders the route's record and navigate walks unless present; returns the walk's folder."""
    work = os.path.join(build, "bench-daemon")
    walk = os.path.join(work, "long")
    os.makedirs(work, exist_ok=True)
    if not os.path.exists(os.path.join(walk, "navigate", "rgb.txt")):
        scene = os.path.join(work, "long.json")
        with open(scene, "w") as f:
            json.dump(SCENE, f)
        log("rendering the route")
        subprocess.run([os.path.join(build, "tools/cli/blindnav"), "sim", "--scene", scene, "--out", walk],
                       check=True, stdout=subprocess.DEVNULL)
    return walk


def frame_count(walk):
    with open(os.path.join(walk, "record", "rgb.txt")) as f:
        return sum(1 for line in f if line.strip() and not line.startswith("#"))

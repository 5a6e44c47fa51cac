#!/usr/bin/env python3
"""blindnavd in navigate mode, in real time, on an 800-frame route map (the daemon issue's bars).

Renders a ~33 m route (about 810 frames at 30 fps), records its map with `blindnav record`, then
starts the daemon in navigate mode (as after a reboot) and replays the user's walk at 30 fps with
the detector at 5 Hz when the shared models are present. Reports, as medians of the runs:
start-up to the first cue and to the first guidance cue, capture-to-processed and capture-to-cue
latency (p99), dropped frames, processed fps, detector rate, peak resident memory.
With --emulated CROSS_BUILD SYSROOT the daemon is the aarch64 build's, run under qemu-aarch64 (the
route and its map still come from BUILD_DIR's native tools): its peak resident memory (qemu's own
JIT and code cache included) cross-checks the ARM build's allocations; it does not keep up with
30 fps under emulation, so its pace and latencies say nothing about the device.
usage: bench_daemon.py BUILD_DIR [RUNS] [--emulated CROSS_BUILD SYSROOT]
"""
import argparse, json, os, socket, statistics, subprocess, sys, time

parser = argparse.ArgumentParser()
parser.add_argument("build", nargs="?", default="build")
parser.add_argument("runs", nargs="?", type=int, default=3)
parser.add_argument("--emulated", nargs=2, metavar=("CROSS_BUILD", "SYSROOT"))
args = parser.parse_args()
build = os.path.abspath(args.build)
runs = args.runs
root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
exe = os.path.join(build, "tools/cli/blindnav")
daemon_command = [os.path.join(build, "daemon/blindnavd")]
if args.emulated:
    cross, sysroot = (os.path.abspath(a) for a in args.emulated)
    daemon_command = ["qemu-aarch64", "-L", sysroot, os.path.join(cross, "daemon/blindnavd")]
work = os.path.join(build, "bench-daemon")
os.makedirs(work, exist_ok=True)


def log(*a):
    print("bench_daemon:", *a, file=sys.stderr, flush=True)


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from long_route import ensure_long_route, frame_count  # noqa: E402

walk = ensure_long_route(build, log)
store = os.path.join(work, "maps")
if not os.path.exists(os.path.join(store, "route-1.map")):
    os.makedirs(store, exist_ok=True)
    log("recording its map")
    subprocess.run([exe, "record", "--camera", walk + "/record/camera.yaml", "--images", walk + "/record",
                    "--map-out", store + "/route-1.map", "--sequential"], check=True, stdout=subprocess.DEVNULL)
frames_recorded = frame_count(walk)

models = os.environ.get("BLINDNAV_MODELS", os.path.join(root, "..", "shared", "models"))
detector = "model: none"
if os.path.isdir(os.path.join(models, "yolo-fastest-1.1-xl")):
    detector = ("model: yolo-fastest-1.1-xl\n  dir: %s\n  manifest: %s\n  rate_hz: 5"
                % (os.path.join(models, "yolo-fastest-1.1-xl"), os.path.join(root, "models/manifest.json")))
sock = os.path.join(work, "control.sock")
config = os.path.join(work, "blindnavd.yaml")
with open(config, "w") as f:
    f.write("""camera:
  source: replay
  calibration: %s/navigate/camera.yaml
  real_time: true
maps:
  store: maps
  usb_mount: usb
haptics:
  backend: in_process
audio:
  device: bench_null
  alsa_config: |
    pcm.bench_null { type null }
detector:
  %s
state_file: state.json
control_socket: control.sock
""" % (walk, detector))


def command(line):
    s = socket.socket(socket.AF_UNIX)
    s.connect(sock)
    s.sendall((line + "\n").encode())
    data = b""
    while not data.endswith(b"\n"):
        chunk = s.recv(65536)
        if not chunk:
            break
        data += chunk
    s.close()
    return data.decode().strip()


def peak_rss_mb(pid):
    for line in open("/proc/%d/status" % pid):
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024.0
    return 0.0


results = []
for run in range(runs):
    with open(os.path.join(work, "state.json"), "w") as f:
        json.dump({"map": "route-1", "mode": "navigate", "reverse": False}, f)
    logf = open(os.path.join(work, "daemon-%d.log" % run), "w")
    t0 = time.monotonic()
    p = subprocess.Popen(daemon_command + ["--config", config], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                         bufsize=1)
    first_cue = first_guidance = None
    # Start-up: until the daemon says it navigates (map loaded, localizer ready).
    while True:
        line = p.stdout.readline()
        if not line:
            raise SystemExit("daemon ended early, see " + logf.name)
        logf.write(line)
        if line.startswith("cue") and first_cue is None:
            first_cue = time.monotonic() - t0
        if line.startswith("cue") and "Navigating" in line:
            first_guidance = time.monotonic() - t0
            break
    command("replay " + walk + "/navigate")
    replay_start = time.monotonic()
    while True:
        s = json.loads(command("status"))
        if s["source"] == "ended" and s["actions_pending"] == 0:
            break
        time.sleep(0.2)
    wall = time.monotonic() - replay_start
    time.sleep(0.3)
    s = json.loads(command("status"))
    rss = peak_rss_mb(p.pid)
    command("quit")
    for line in p.stdout:
        logf.write(line)
    p.wait()
    f = s["frames"]
    r = {
        "startup_first_cue_s": first_cue,
        "startup_navigating_s": first_guidance,
        "frames": f["captured"],
        "processed_fps": f["processed"] / wall,
        "dropped_percent": 100.0 * f["dropped_capture"] / max(1, f["captured"]),
        "capture_to_processed_p99_ms": s["latency"]["capture_to_processed"]["p99_ms"],
        "capture_to_processed_median_ms": s["latency"]["capture_to_processed"]["median_ms"],
        "capture_to_cue_p99_ms": s["latency"]["capture_to_cue"]["p99_ms"],
        "cues_timed": s["latency"]["capture_to_cue"]["n"],
        "detector_hz": s.get("detector", {}).get("runs", 0) / wall,
        "detector_median_ms": s.get("detector", {}).get("ms", {}).get("median_ms", 0),
        "peak_rss_mb": rss,
        "localized_state": s.get("session", {}).get("state"),
    }
    log("run", run + 1, json.dumps(r))
    results.append(r)

summary = {"program": "bench_daemon" + (" (aarch64 under qemu)" if args.emulated else ""),
           "map_frames": frames_recorded,
           "map_bytes": os.path.getsize(store + "/route-1.map"), "runs": runs}
for k in results[0]:
    vals = [r[k] for r in results if isinstance(r[k], (int, float)) and r[k] is not None]
    summary[k] = statistics.median(vals) if vals else results[0][k]
print(json.dumps(summary))

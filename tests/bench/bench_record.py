#!/usr/bin/env python3
"""`blindnav record`, threaded, on the ~810-frame route (issue 4's speed and memory bars).

Two ways, RUNS times each (medians and ranges reported; keyframe counts differ run to run, and
memory follows them):
- as fast as tracking takes frames: the whole run, final adjustment included, against N/30 s;
- at the camera's rate (--real-time): the latest a frame was taken after its time, and how long
  the map takes to finish after the walk (the final adjustment, the frames solved again).
Peak resident memory of both, against 300 MB.
usage: bench_record.py BUILD_DIR [RUNS]
"""
import json, os, re, statistics, subprocess, sys, tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from long_route import ensure_long_route, frame_count  # noqa: E402

build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build")
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
exe = os.path.join(build, "tools/cli/blindnav")


def log(*a):
    print("bench_record:", *a, file=sys.stderr, flush=True)


walk = ensure_long_route(build, log)
frames = frame_count(walk)


def record(paced):
    args = [exe, "record", "--camera", walk + "/record/camera.yaml", "--images", walk + "/record"]
    if paced:
        args.append("--real-time")
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        p = subprocess.Popen(args, stdout=out, stderr=err, text=True)
        # wait4, not wait: the kernel's peak resident memory of this child alone.
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        out, err = out.read(), err.read()
    if p.returncode != 0:
        raise SystemExit("record failed:\n" + err[-2000:])
    j = json.loads(out.strip().splitlines()[-1])
    finish = re.search(r"solved again in ([0-9.e+-]+) s", err)
    late = re.search(r"taken at most ([0-9.e+-]+) ms", err)
    return {"seconds": j["seconds"], "keyframes": j["keyframes"], "tracked": j["tracked"],
            "peak_rss_mb": usage.ru_maxrss / 1024.0,
            "finish_s": float(finish.group(1)) if finish else None,
            "most_late_ms": float(late.group(1)) if late else None}


summary = {"program": "bench_record", "frames": frames, "runs": runs, "real_time_s": frames / 30.0}
for paced in (False, True):
    name = "camera_rate" if paced else "as_fast"
    results = []
    for i in range(runs):
        r = record(paced)
        log(name, "run", i + 1, json.dumps(r))
        results.append(r)
    for k in results[0]:
        vals = [r[k] for r in results if r[k] is not None]
        if vals:
            summary[name + "_" + k] = statistics.median(vals)
            summary[name + "_" + k + "_range"] = [min(vals), max(vals)]
summary["rss_bar_mb"] = 300
print(json.dumps(summary))

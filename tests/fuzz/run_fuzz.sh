#!/bin/sh
# Builds the map file fuzzer with Debian's clang (libFuzzer + ASan + UBSan) and runs it for a bounded
# time from a small valid map. Exit 77 (ctest: skipped) when clang-14 or its runtime is missing.
# The library sources are compiled once, two at a time, and serve both the fuzzer and the seed maker.
# usage: run_fuzz.sh WORK_DIR SECONDS
set -eu
work=$1
seconds=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
cxx=$(command -v clang++-14 || true)
if [ -z "$cxx" ]; then echo "SKIP: clang++-14 not installed (make deps installs it)"; exit 77; fi
mkdir -p "$work/corpus" "$work/obj"
flags="-std=c++20 -O1 -g -I$src -I/usr/include/eigen3 -I/usr/include/opencv4"
sanitize="-fsanitize=address,undefined"
sources="core/mapfile/map_file.cpp core/mapfile/byte_stream.cpp core/data/map.cpp core/data/keyframe.cpp
  core/data/map_point.cpp core/feature/feature_grid.cpp core/feature/brief_pattern.cpp
  core/camera/pinhole_camera.cpp core/camera/camera_settings.cpp core/camera/rolling_shutter.cpp
  tests/support/map_fixture.cpp
  tests/fuzz/make_seed.cpp tests/fuzz/fuzz_map_file.cpp"
libs="-lopencv_core -lz $(pkg-config --libs absl_flat_hash_map)"
echo "fuzz: building with $cxx"
# Probe the libFuzzer runtime first: without it there is nothing to run.
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' \
  >"$work/probe.cpp"
if ! $cxx -fsanitize=fuzzer "$work/probe.cpp" -o "$work/probe" 2>"$work/build.log"; then
  if grep -q "libclang_rt.fuzzer\|cannot find.*fuzzer" "$work/build.log"; then
    echo "SKIP: libFuzzer runtime missing (libclang-rt-14-dev)"; exit 77
  fi
  cat "$work/build.log"; exit 1
fi
: >"$work/build.log"
pids=""
n=0
for s in $sources; do
  o="$work/obj/$(echo "$s" | tr / _).o"
  $cxx $flags $sanitize -fsanitize=fuzzer-no-link -c "$src/$s" -o "$o" 2>>"$work/build.log" &
  pids="$pids $!"
  n=$((n + 1))
  if [ $((n % 2)) -eq 0 ]; then
    for p in $pids; do wait "$p" || { cat "$work/build.log"; exit 1; }; done
    pids=""
  fi
done
for p in $pids; do wait "$p" || { cat "$work/build.log"; exit 1; }; done
objs=$(for s in $sources; do echo "$work/obj/$(echo "$s" | tr / _).o"; done)
lib_objs=$(echo "$objs" | grep -v "make_seed\|fuzz_map_file")
$cxx $sanitize -fsanitize=fuzzer $lib_objs "$work/obj/tests_fuzz_fuzz_map_file.cpp.o" $libs \
  -o "$work/fuzz_map_file"
$cxx $sanitize $lib_objs "$work/obj/tests_fuzz_make_seed.cpp.o" $libs -o "$work/make_seed"
"$work/make_seed" "$work/corpus/seed.map"
echo "fuzz: running for ${seconds}s from a $(wc -c <"$work/corpus/seed.map")-byte seed"
"$work/fuzz_map_file" -max_total_time="$seconds" -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
    "$work/corpus" >"$work/fuzz.log" 2>&1 || { tail -n 60 "$work/fuzz.log"; echo "fuzz: FAILED"; exit 1; }
tail -n 12 "$work/fuzz.log"

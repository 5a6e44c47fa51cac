#!/bin/sh
# Builds the map file fuzzer with Debian's clang (libFuzzer + ASan + UBSan) and runs it for a bounded
# time from a small valid map. Exit 77 (ctest: skipped) when clang-14 or its runtime is missing.
# usage: run_fuzz.sh WORK_DIR SECONDS
set -eu
work=$1
seconds=$2
src=$(cd "$(dirname "$0")/../.." && pwd)
cxx=$(command -v clang++-14 || true)
if [ -z "$cxx" ]; then echo "SKIP: clang++-14 not installed (make deps installs it)"; exit 77; fi
mkdir -p "$work/corpus"
flags="-std=c++20 -O1 -g -I$src -I/usr/include/eigen3 -I/usr/include/opencv4"
lib_sources="$src/core/mapfile/map_file.cpp $src/core/mapfile/byte_stream.cpp $src/core/data/map.cpp
  $src/core/data/keyframe.cpp $src/core/data/map_point.cpp $src/core/feature/feature_grid.cpp
  $src/core/feature/brief_pattern.cpp $src/core/camera/pinhole_camera.cpp $src/core/camera/camera_settings.cpp"
libs="-lopencv_core -lz"
echo "fuzz: building with $cxx"
if ! $cxx $flags -fsanitize=fuzzer-no-link,address,undefined -fsanitize=fuzzer $lib_sources \
     "$src/tests/fuzz/fuzz_map_file.cpp" $libs -o "$work/fuzz_map_file" 2>"$work/build.log"; then
  if grep -q "libclang_rt.fuzzer\|cannot find.*fuzzer" "$work/build.log"; then
    echo "SKIP: libFuzzer runtime missing (libclang-rt-14-dev)"; exit 77
  fi
  cat "$work/build.log"; exit 1
fi
$cxx $flags $lib_sources "$src/tests/support/map_fixture.cpp" "$src/tests/fuzz/make_seed.cpp" $libs -o "$work/make_seed"
"$work/make_seed" "$work/corpus/seed.map"
echo "fuzz: running for ${seconds}s from a $(wc -c <"$work/corpus/seed.map")-byte seed"
"$work/fuzz_map_file" -max_total_time="$seconds" -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 \
    "$work/corpus" >"$work/fuzz.log" 2>&1 || { tail -n 60 "$work/fuzz.log"; echo "fuzz: FAILED"; exit 1; }
tail -n 12 "$work/fuzz.log"

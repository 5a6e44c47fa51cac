# The front door. `make demo` and `make test` are all a new machine needs (see README.md).
SHELL := /bin/bash
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

# The exact Debian packages the project builds and tests with.
DEBIAN_PACKAGES := build-essential cmake pkg-config clang-14 libclang-rt-14-dev clang-format \
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev \
  libopencv-features2d-dev libopencv-calib3d-dev libopencv-dnn-dev \
  libeigen3-dev libceres-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev \
  libpng-dev libjpeg62-turbo-dev zlib1g-dev libssl-dev libabsl-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libasound2-dev libgpiod-dev libhidapi-dev libsystemd-dev libespeak-ng-dev espeak-ng-data \
  file lintian

# The wearable's build (toolchain/README.md): a cross compiler and qemu on this machine, and the
# target's libraries, Debian's arm64 packages of the same list, in a sysroot.
CROSS_BUILD ?= build-aarch64
CROSS_SYSROOT ?= $(CURDIR)/build-aarch64-sysroot
CROSS_CPU ?= cortex-a72
CROSS_HOST_PACKAGES := g++-aarch64-linux-gnu qemu-user mmdebstrap
CROSS_TARGET_PACKAGES := libc6-dev libstdc++-12-dev libblas-dev liblapack-dev \
  $(filter-out build-essential cmake pkg-config clang-14 libclang-rt-14-dev clang-format file lintian,$(DEBIAN_PACKAGES))

.PHONY: all build deps test demo bench asan tsan format clean cross-deps cross cross-test deb

all: build

deps:
	@missing=$$(for p in $(DEBIAN_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed$$' || echo $$p; done); \
	if [ -z "$$missing" ]; then echo "deps: all $(words $(DEBIAN_PACKAGES)) Debian packages present"; exit 0; fi; \
	echo "deps: missing: $$missing"; \
	if [ "$$(id -u)" != 0 ]; then echo "deps: run 'make deps' as root (or: sudo apt-get install $$missing)"; exit 1; fi; \
	export DEBIAN_FRONTEND=noninteractive; \
	apt-get update -q && apt-get install -y -q --no-install-recommends $$missing

cross-deps:
	@missing=$$(for p in $(CROSS_HOST_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed$$' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "cross-deps: missing: $$missing"; \
	  if [ "$$(id -u)" != 0 ]; then echo "cross-deps: run 'make cross-deps' as root"; exit 1; fi; \
	  export DEBIAN_FRONTEND=noninteractive; \
	  apt-get update -q && apt-get install -y -q --no-install-recommends $$missing; \
	else echo "cross-deps: all $(words $(CROSS_HOST_PACKAGES)) host packages present"; fi
	toolchain/make-sysroot.sh $(CROSS_SYSROOT) $(CROSS_TARGET_PACKAGES)

$(CROSS_BUILD)/CMakeCache.txt:
	cmake -S . -B $(CROSS_BUILD) -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE=toolchain/aarch64-linux-gnu.cmake \
	    -DBLINDNAV_SYSROOT=$(CROSS_SYSROOT) -DBLINDNAV_CPU=$(CROSS_CPU) -DBLINDNAV_BUILD_BENCH=OFF $(CMAKE_FLAGS)

cross: cross-deps $(CROSS_BUILD)/CMakeCache.txt
	cmake --build $(CROSS_BUILD) -j $(JOBS)

# The two programs and the unit tests, built for ARM; the tests run under qemu-aarch64
# (toolchain/README.md says why not the integration tests). CROSS_TEST_EXCLUDE: a ctest -E
# pattern of tests to leave out (CI leaves out the slowest, see .ci/run).
CROSS_TEST_EXCLUDE ?=
cross-test: cross-deps $(CROSS_BUILD)/CMakeCache.txt
	cmake --build $(CROSS_BUILD) -j $(JOBS) --target blindnavd blindnav unit_tests
	cd $(CROSS_BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 1800 -L unit \
	    $(if $(CROSS_TEST_EXCLUDE),-E '$(CROSS_TEST_EXCLUDE)')

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

build: $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

test: deps
	$(MAKE) build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS) --timeout 900

# The Debian package, in out/ (cmake/Package.cmake): of the native build, or with ARCH=arm64 of
# the cross build (its Depends are the native package's, checked by packaging/cross-depends.sh).
ARCH ?= $(shell dpkg --print-architecture)
PACKAGED := blindnavd blindnav blindnav_opencv_media
deb: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS) --target $(PACKAGED)
	cd $(BUILD) && cpack -G DEB -B $(CURDIR)/out
ifeq ($(ARCH),arm64)
	$(MAKE) cross-deps $(CROSS_BUILD)/CMakeCache.txt
	cmake --build $(CROSS_BUILD) -j $(JOBS) --target $(PACKAGED)
	depends=$$(packaging/cross-depends.sh out/blindnav_*_$$(dpkg --print-architecture).deb $(CROSS_BUILD)) && \
	cd $(CROSS_BUILD) && cpack -G DEB -B $(CURDIR)/out -D CPACK_DEBIAN_PACKAGE_ARCHITECTURE=arm64 \
	    -D CPACK_DEBIAN_PACKAGE_SHLIBDEPS=OFF -D "CPACK_DEBIAN_PACKAGE_DEPENDS=$$depends"
endif
	@ls -l out/*.deb

# The main job on a built-in synthetic route: sim -> record -> verify -> navigate (a few minutes).
demo: deps
	$(MAKE) build
	tools/demo/run_demo.sh $(BUILD)

bench: deps
	$(MAKE) build
	tests/bench/run_benchmarks.sh $(BUILD)

asan: deps
	$(MAKE) build BUILD=build-asan CMAKE_FLAGS="-DBLINDNAV_SANITIZE=address -DBLINDNAV_BUILD_BENCH=OFF"
	cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    ctest --output-on-failure -j $(JOBS) --timeout 1800

tsan: deps
	$(MAKE) build BUILD=build-tsan CMAKE_FLAGS="-DBLINDNAV_SANITIZE=thread -DBLINDNAV_BUILD_BENCH=OFF"
	cd build-tsan && TSAN_OPTIONS="halt_on_error=1 suppressions=$(CURDIR)/tests/tsan.supp" ctest --output-on-failure -j $(JOBS) --timeout 1800

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

clean:
	rm -rf build build-asan build-tsan $(CROSS_BUILD)

# Thin wrapper: the real build is CMake. `make demo` builds the kinvis program and runs the main
# job; `make test` builds everything (tests and benchmarks too) and runs the tests.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps configure build test demo bench soak sanitize fuzz fuzz-build tsan clean

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS) >/dev/null

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	# Passive OpenMP waits: parallel test processes share the cores without spinning each other out.
	cd $(BUILD) && OMP_WAIT_POLICY=PASSIVE ctest --output-on-failure -j $(JOBS) --timeout 600

# The demo needs only the kinvis program, not the test suite and the benchmarks (issue 19).
demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target kinvis
	$(BUILD)/apps/kinvis/kinvis demo -o kinvis-demo.mp4

bench: build
	$(BUILD)/apps/kinvis/kinvis bench --out $(BUILD)/bench.json

# Soak benchmark (scripts/soak, docs/PERFORMANCE.md): 1 M steps on a mesh and on a volume with every
# rule on; no NaN, the count constant, on the surface, resident memory flat. Minutes; not in `test`.
soak: configure
	cmake --build $(BUILD) -j $(JOBS) --target kinvis
	scripts/soak --kinvis $(BUILD)/apps/kinvis/kinvis --out $(BUILD)/soak

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer. Without the Python package
# (and so the ParaView plugin): python3 can load an ASan module only with libasan preloaded, and
# both front ends call the library the C++ suite covers.
# ASAN_OPTIONS: GCC 12's LeakSanitizer took a dynamic-TLS entry of `kinvis play`'s main thread
# that was no block (at 0x3dc0, 100 GB long) and its tracer crashed at exit; without tracking
# __tls_get_addr it scans the static TLS only (docs/hardening.md, "ASan + UBSan over the whole
# suite").
sanitize:
	ASAN_OPTIONS=intercept_tls_get_addr=0 LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp:print_suppressions=0 \
	$(MAKE) test BUILD=build-asan CMAKE_FLAGS="-DKINVIS_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINVIS_BUILD_BENCH=OFF -DKINVIS_BUILD_PYTHON=OFF"

# libFuzzer targets (fuzz/, clang + ASan + UBSan, docs/hardening.md): builds them in build-fuzz,
# writes the seeds and runs each target FUZZ_SECONDS (default 180) in turn. Not part of `test`.
FUZZ_CMAKE = CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Fuzz \
	-DKINVIS_FUZZ=ON -DKINVIS_BUILD_TESTS=OFF -DKINVIS_BUILD_BENCH=OFF -DKINVIS_BUILD_RENDER=OFF -DKINVIS_BUILD_PYTHON=OFF $(CMAKE_FLAGS)
CLANG_DEPS = clang-14 libclang-rt-14-dev libomp-14-dev
fuzz-build:
	scripts/install-deps $(CLANG_DEPS)
	$(FUZZ_CMAKE) >/dev/null
	cmake --build build-fuzz -j $(JOBS)
	scripts/make-fuzz-seeds build-fuzz

fuzz: fuzz-build
	scripts/fuzz

# ThreadSanitizer (clang, LLVM's libomp + Archer so OpenMP is understood): the simulation, the PTF
# rebuilder, the viewer's worker threads and the study server, on their tests. Not part of `test`.
TSAN_TESTS = kinvis_particles_tests kinvis_volume_tests kinvis_viewer_tests kinvis_study_tests kinvis_core_tests
tsan:
	scripts/install-deps $(CLANG_DEPS)
	CC=clang-14 CXX=clang++-14 cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Tsan -DKINVIS_TSAN=ON \
	  -DKINVIS_BUILD_BENCH=OFF $(CMAKE_FLAGS) >/dev/null
	cmake --build build-tsan -j $(JOBS) --target kinvis $(TSAN_TESTS)
	scripts/tsan build-tsan

clean:
	rm -rf $(BUILD)

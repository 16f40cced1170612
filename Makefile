# Thin wrapper: the real build is CMake. `make demo` builds the kinvis program and runs the main
# job; `make test` builds everything (tests and benchmarks too) and runs the tests.
BUILD ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: deps configure build test demo bench sanitize clean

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

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize:
	LSAN_OPTIONS=suppressions=$(CURDIR)/scripts/lsan.supp:print_suppressions=0 \
	$(MAKE) test BUILD=build-asan CMAKE_FLAGS="-DKINVIS_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DKINVIS_BUILD_BENCH=OFF"

clean:
	rm -rf $(BUILD)

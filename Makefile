# hottear — thin wrapper: install Debian packages, configure, build, run.
# The two commands a user needs are `make demo` and `make test` (see README.md).

BUILD_DIR     ?= build
ASAN_DIR      ?= build-asan
BUILD_TYPE    ?= Release
JOBS          ?= $(shell nproc)
CMAKE_FLAGS   ?=

DEB_PACKAGES := cmake g++ make pkg-config \
  libdeal.ii-dev libeigen3-dev libcgal-dev libsundials-dev libmumps-dev \
  libsuitesparse-dev libopenblas-dev libgtest-dev libgmock-dev \
  openmpi-bin librsvg2-bin

SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps configure build demo test test-asan bench clean

all: build

# Installs only what is missing; apt-get update runs once, and only if something is missing.
deps:
	@missing=""; \
	for p in $(DEB_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "hottear: installing missing Debian packages:$$missing"; \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get update -qq && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing >/dev/null || exit 1; \
	fi

configure: deps
	@cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS) >/dev/null

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(BUILD_DIR)/bin/hottear demo --output demo-output
	$(BUILD_DIR)/bin/hottear cast examples/casting/casting.prm --output demo-output/casting
	@echo ""
	@echo "The RVE demo is in demo-output/ (rve.svg, history.csv, summary.json)."
	@echo "The one-way coupled casting is in demo-output/casting/:"
	@echo "  points.csv    one row per RVE point and output step (T, g_s, D, P, stress, K, margin, pores, status)"
	@echo "  events.csv    RVE retries, cuts, interpolations and hot tears"
	@echo "  summary.json  critical_point: which point, when and why"
	@echo "  risk.pvd      the hot-tear risk at the points beside the classical criteria (paraview demo-output/casting/risk.pvd)"
	@echo "  fields.pvd    the casting's temperature, stress, pressure and criteria fields"

test-asan: deps
	@cmake -S . -B $(ASAN_DIR) -DCMAKE_BUILD_TYPE=Debug -DHOTTEAR_WITH_DEALII=OFF -DHOTTEAR_SANITIZE=ON >/dev/null
	@cmake --build $(ASAN_DIR) -j $(JOBS)
	cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -LE slow

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -LE slow
	$(MAKE) --no-print-directory test-asan

# Benchmark programs (Release): tessellation up to 10^6 grains (~1 min), then
# the thermal model's work-precision runs (~4 min), then the RVE mechanics (~8 min).
# Tables: docs/benchmarks.md, docs/macro.md.
bench: build
	$(BUILD_DIR)/bin/bench_tessellation 1000 10000 100000 1000000 --repeat 3
	$(BUILD_DIR)/bin/bench_thermal bench-thermal-output
	$(BUILD_DIR)/bin/bench_mechanics --csv $(BUILD_DIR)/bench-mechanics-output

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR)

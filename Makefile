# The two commands of the README: `make demo` and `make test`. Both run the
# set-up first (scripts/setup.sh is fast when everything is present).
BUILD ?= build
JOBS ?= $(shell nproc)
VENV := .venv
PRIMSERVO := $(BUILD)/primservo
DEMO_OUT ?= out/demo

.PHONY: all setup configure build app test test-cpp test-python demo bench footage clean

all: build

setup:
	@JOBS=$(JOBS) bash scripts/setup.sh

# A build folder configured for another path (a copied or moved checkout) is
# removed first: CMake would stop on its cache.
configure: setup
	@bash scripts/fresh_build_dir.sh . $(BUILD)
	@mkdir -p $(BUILD)
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD)/cmake.log 2>&1 || (cat $(BUILD)/cmake.log; exit 1)

# everything, tests included
build: configure
	@cmake --build $(BUILD) -j $(JOBS)

# the executable alone (demo, bench)
app: configure
	@cmake --build $(BUILD) -j $(JOBS) --target primservo

test: build
	@$(MAKE) --no-print-directory test-cpp test-python

test-cpp:
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# pytest exits 5 when it collects no test: the project ships tests, so that
# means something is broken (a moved folder, a bad pattern) and fails loudly.
test-python:
	@PRIMSERVO=$(abspath $(PRIMSERVO)) BARE_ME_TRACK=$(abspath $(BUILD)/tools/bare_me_track) MPLBACKEND=Agg $(VENV)/bin/python -m pytest -q tests/python; \
	status=$$?; \
	if [ $$status -eq 5 ]; then echo "make: pytest collected no test in tests/python"; exit 1; fi; \
	exit $$status

demo: app
	@bash scripts/demo.sh $(PRIMSERVO) $(DEMO_OUT)

bench: configure
	@cmake --build $(BUILD) -j $(JOBS) --target primservo bench_render bench_control bench_tracking bench_startup_floor
	@bash scripts/bench.sh $(PRIMSERVO)

# every table of the README's "Fast footage" section (about 5 min on a 2-core machine)
footage: configure
	@cmake --build $(BUILD) -j $(JOBS) --target primservo bare_me_track
	@bash scripts/footage.sh $(PRIMSERVO) $(BUILD)/tools/bare_me_track

clean:
	rm -rf $(BUILD) build-python out

# egonav: the two commands of the README quick start.
#   make demo   install dependencies, build, simulate a walk, label it, export it, report
#   make test   install dependencies, build, run the whole test suite
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
DEMO_DIR ?= demo-out
EGONAV := $(BUILD_DIR)/app/egonav

.PHONY: all deps configure build test demo bench clean

all: build

deps:
	bash third_party/install-deps.sh

$(BUILD_DIR)/build.ninja:
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release

configure: $(BUILD_DIR)/build.ninja

build: deps configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS)

demo: build
	bash scripts/demo.sh $(EGONAV) $(DEMO_DIR)

bench: build
	bash scripts/bench.sh $(BUILD_DIR)

clean:
	rm -rf $(BUILD_DIR) $(DEMO_DIR)

# Two-command quick start: `make demo` and `make test`. Both install missing Debian packages
# first (scripts/install-deps, as root), then build in build/.
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
DEMO_OUT ?= $(BUILD_DIR)/demo

.PHONY: all deps configure build test demo bench format clean

all: build

deps:
	@bash scripts/install-deps

configure: deps
	@cmake -S . -B $(BUILD_DIR) $(CMAKE_FLAGS)

build: configure
	@cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	@cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

demo: build
	@bash scripts/demo $(BUILD_DIR) $(DEMO_OUT)

bench: build
	@bash scripts/bench $(BUILD_DIR)

format:
	@find include src apps tests bench -name '*.hpp' -o -name '*.cpp' | xargs clang-format -i

clean:
	@rm -rf $(BUILD_DIR)

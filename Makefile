# granudrag front door. Two commands set everything up on a fresh Debian 12:
#   make paper   install missing packages, configure, build, run the paper pipeline
#   make extensions   the study beyond the paper (docs/extensions.md), ~1 h 40 min on 2 cores
#   make test    install missing packages, configure, build, run the whole test suite
# Also: make build, make bench, make fuzz, make format, make clean, and
#   make figure-references   regenerate figures/reference/ on purpose (docs/figures.md)
#   make parameters-doc      regenerate docs/parameters.md from the schema
BUILD_DIR ?= build
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# Instruction set of the DEM engine: x86-64-v3 (AVX2) where this CPU has it,
# else the portable baseline. Both give the same bits (docs/performance.md);
# `make ARCH= ...` forces the portable build (for a cluster whose nodes may
# lack AVX2). Read when the build folder is first configured.
ARCH ?= $(shell grep -qw avx2 /proc/cpuinfo 2>/dev/null && echo x86-64-v3)

.PHONY: deps configure build test bench format clean figure-references parameters-doc fuzz
.DEFAULT_GOAL := build

deps:
	@./scripts/install-deps.sh

$(BUILD_DIR)/build.ninja: CMakeLists.txt | deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRANUDRAG_ARCH=$(ARCH) $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/build.ninja

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD_DIR) --output-on-failure -j $(JOBS) --timeout 900

# The figure regression references: the ci profile from a cold cache, its
# figures and their data copied into figures/reference/mesa-<version>/.
figure-references: build
	rm -rf $(BUILD_DIR)/ci-profile
	GRANUDRAG_UPDATE_REFERENCES=1 ctest --test-dir $(BUILD_DIR) --output-on-failure -R 'FigureRegression'
	@git status --short figures/reference

# docs/parameters.md is `granudrag params --markdown` (a test checks it).
parameters-doc: build
	$(BUILD_DIR)/granudrag params --markdown > docs/parameters.md

bench: build
	./scripts/bench.sh $(BUILD_DIR)

# libFuzzer on the config loader and the artifact reader, FUZZ_TIME seconds
# each (both at once, one per core), in a clang + sanitizer build of their
# own (fuzz/, build-fuzz/); docs/reliability.md.
FUZZ_TIME ?= 600
FUZZ_DIR ?= build-fuzz
fuzz:
	@./scripts/install-deps.sh --fuzz
	cmake -S fuzz -B $(FUZZ_DIR) -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
	cmake --build $(FUZZ_DIR) -j $(JOBS)
	./scripts/fuzz.sh $(FUZZ_DIR) $(FUZZ_TIME)

format:
	clang-format -i $$(git ls-files '*.cpp' '*.h')

clean:
	rm -rf $(BUILD_DIR)

include Makefile.paper

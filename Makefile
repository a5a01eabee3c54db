# The one entry point: setup, build, run, test, bench, demo.
# Every target works on a fresh machine: it installs only what is missing.
SHELL := /bin/bash
ROOT := $(abspath .)
BUILD := $(ROOT)/build
BUILD_ASAN := $(ROOT)/build-asan
CMAKE_GEN := $(shell command -v ninja >/dev/null 2>&1 && echo "-G Ninja")
JOBS := $(shell nproc)

# Debian packages the project needs (build, runtime, tests, benchmarks).
DEB_PACKAGES := build-essential cmake ninja-build pkg-config git \
  luajit libluajit-5.1-dev libexpat1-dev chromium rt-tests valgrind can-utils \
  clang libclang-rt-14-dev lua5.1 time util-linux \
  qemu-system-x86 linux-image-amd64 busybox-static systemd dpkg-dev clang-format \
  stress-ng gcovr

.PHONY: setup build build-runtime build-asan build-ts run test test-runtime \
  test-asan test-ts test-shared-schema test-editor test-e2e bench demo clean catalog install package format lint golden \
  fuzz fuzz-ts stress-test coverage mutation test-mutation-sample

setup:
	@bash scripts/setup.sh $(DEB_PACKAGES)

build: setup build-runtime build-ts

# Configured again on every build (about a second): a tool some tests need
# that was missing at the first configure is looked for again, and with
# UBX_REQUIRE_ALL_TESTS a missing one stops the build with its reason
# instead of leaving its tests out (runtime/cmake/UbxTestTool.cmake).
build-runtime:
	@if [ ! -f $(BUILD)/build.ninja ] && [ ! -f $(BUILD)/Makefile ]; then \
	  cmake -S runtime -B $(BUILD) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUBX_REQUIRE_ALL_TESTS=ON >/dev/null; \
	else cmake -S runtime -B $(BUILD) -DUBX_REQUIRE_ALL_TESTS=ON >/dev/null; fi
	cmake --build $(BUILD) -j $(JOBS)

# The sanitizer build uses clang, the main build gcc: every test runs with
# both compilers' warnings as errors, and once under ASan+UBSan.
build-asan:
	@if [ ! -f $(BUILD_ASAN)/build.ninja ] && [ ! -f $(BUILD_ASAN)/Makefile ]; then \
	  CC=clang CXX=clang++ cmake -S runtime -B $(BUILD_ASAN) $(CMAKE_GEN) -DCMAKE_BUILD_TYPE=Debug -DUBX_SANITIZE=ON -DUBX_REQUIRE_ALL_TESTS=ON >/dev/null; \
	else cmake -S runtime -B $(BUILD_ASAN) -DUBX_REQUIRE_ALL_TESTS=ON >/dev/null; fi
	cmake --build $(BUILD_ASAN) -j $(JOBS)

build-ts:
	npm run build --workspace @usc/shared-schema
	npm run build --workspace @usc/editor

run: build
	@echo "usc editor: http://localhost:5173"
	npm run dev --workspace @usc/editor

# Every suite runs even when one fails; each one's output is kept in
# build/test-logs/ and scripts/test-summary.sh ends with what ran, what was
# skipped and why, and what was left out at configure time (under CI=true
# a skip or a test left out is a failure).
TEST_LOGS := $(BUILD)/test-logs
TEST_SUITES := lint test-runtime test-asan test-shared-schema test-editor test-e2e test-mutation-sample

test: build build-asan
	@mkdir -p $(TEST_LOGS); rm -f $(TEST_LOGS)/*.log; status=0; \
	for t in $(TEST_SUITES); do \
	  $(MAKE) --no-print-directory $$t 2>&1 | tee $(TEST_LOGS)/$$t.log; \
	  [ $${PIPESTATUS[0]} -eq 0 ] || { status=1; echo "$$t: FAILED" >> $(TEST_LOGS)/failed.txt; }; \
	done; \
	bash scripts/test-summary.sh $(TEST_LOGS) $(BUILD) $(BUILD_ASAN) || status=1; \
	exit $$status

# One formatter per language: Prettier for TypeScript, clang-format for C
# (.prettierrc.json, .clang-format); `make lint` fails on any file they
# would change, and runs ESLint (typescript-eslint, import-x/no-cycle).
C_SOURCES = $(shell git ls-files '*.c' '*.h' '*.cpp')

format: setup
	npx prettier --write --log-level warn .
	@clang-format -i $(C_SOURCES)

# The type checks cover the tests too (shared-schema's build and Vitest
# and Playwright only strip types): shared-schema's dist is built first,
# the e2e tests import it.
lint: setup
	npx prettier --check --log-level warn .
	@echo "clang-format --dry-run --Werror (C sources)"; clang-format --dry-run --Werror $(C_SOURCES)
	npx eslint --max-warnings 0 .
	npm run --silent typecheck --workspace @usc/shared-schema
	npm run --silent build --workspace @usc/shared-schema
	npm run --silent typecheck --workspace @usc/e2e

test-runtime:
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

test-asan:
	cd $(BUILD_ASAN) && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	  ctest --output-on-failure -j $(JOBS) -LE no-sanitize

# The libFuzzer harnesses (runtime/cmake/UbxFuzz.cmake; make test runs each
# for 20 s inside test-asan) for FUZZ_SECONDS each, two at a time.
FUZZ_SECONDS ?= 60
fuzz: build-asan
	cd $(BUILD_ASAN) && UBX_FUZZ_SECONDS=$(FUZZ_SECONDS) ASAN_OPTIONS=detect_leaks=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS) -L fuzz

test-ts: test-shared-schema test-editor

test-shared-schema:
	npm run test --workspace @usc/shared-schema

test-editor:
	npm run test --workspace @usc/editor

test-e2e:
	UBX_BUILD=$(BUILD) npm run test --workspace @usc/e2e

# The runtime installed under PREFIX (relocatable: docs/install.md), and
# the Debian packages ubx and ubx-dev in build/packages.
PREFIX ?= /usr/local
install: setup build-runtime
	cmake --install $(BUILD) --prefix $(PREFIX)

package: setup build-runtime
	cd $(BUILD) && cpack --config CPackConfig.cmake
	@ls $(BUILD)/packages/*.deb

# Golden files are rewritten only here, after a deliberate change; no test
# and no environment variable can make a test rewrite what it compares.
golden: build-runtime
	cmake --build $(BUILD) --target catalog-golden

# The usc reader's fast-check run (shared-schema/fuzz/README.md) is part
# of `fuzz`; make test runs it for about 30 s.
fuzz: fuzz-ts

fuzz-ts: build-ts
	cd shared-schema && USC_FUZZ_SECONDS=$(FUZZ_SECONDS) npx vitest run src/usc-reader.fuzz.test.ts

# The system tests (robot, example, ptrig, launch, qemu) STRESS_RUNS times
# (default 10) beside stress-ng --cpu 2: they wait for events, not times,
# so load makes them slower, never red (scripts/stress-tests.sh).
stress-test: setup build-runtime
	@bash scripts/stress-tests.sh $(BUILD)

# Line and branch coverage (gcovr over a --coverage build in build-cov,
# Vitest's v8 coverage): coverage/summary.txt, checked against the targets
# (docs/testing.md).
coverage: setup build-ts
	@nice -n 10 bash coverage/run.sh

# The mutation runs (Stryker for the TypeScript, mutation/runtime_mutants.py
# for the runtime's C and Lua): hours on 2 cores, so never part of make
# test; mutation/report.txt says the scores (docs/testing.md: slices,
# samples, how to read it).
mutation: setup build build-ts
	@nice -n 10 bash mutation/run.sh

# A fixed seeded sample of mutants of every area, a few minutes: fails when
# its score is below the area's target (a suite of make test).
test-mutation-sample:
	@nice -n 10 bash mutation/sample.sh

# CASES="editor-page ...": only those cases, their rows replaced in bench/results.json.
bench: build
	@CASES="$(CASES)" bash bench/run.sh $(BUILD)

demo: build
	@bash scripts/demo.sh $(BUILD) 3

clean:
	rm -rf $(BUILD) $(BUILD_ASAN) $(ROOT)/build-cov $(ROOT)/build-mut shared-schema/dist editor/dist

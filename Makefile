# skelfit - make [all|run|test|bench|eval|fuzz|shared|clean] [config=release|debug|sanitize] [werror=0|1]
config ?= release
werror ?= 0

ifeq ($(config),release)
BUILD := build
OPT := -O2 -g
else
BUILD := build/$(config)
endif
ifeq ($(config),debug)
OPT := -O0 -g -DSKELFIT_CHECKS
endif
ifeq ($(config),sanitize)
OPT := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all -DSKELFIT_CHECKS
LDSAN := -fsanitize=address,undefined
endif
ifndef OPT
$(error config must be release, debug or sanitize)
endif

CXX ?= g++
CC ?= gcc
WARN := -Wall -Wextra -Wpedantic $(if $(filter 1,$(werror)),-Werror,)
CXXFLAGS += -std=c++17 $(OPT) $(WARN) -fPIC
LIBFLAGS := -fno-exceptions -fno-rtti
LDFLAGS += $(LDSAN)

LIB_OBJ := $(BUILD)/skelfit_impl.o
SYNTH_OBJ := $(BUILD)/synth.o
TEST_SRC := tests/test_main.cpp tests/test_api.cpp tests/test_obj.cpp tests/test_bvh.cpp tests/test_synth.cpp \
            tests/test_prealign.cpp tests/test_corpus.cpp tests/test_cli.cpp tests/test_limbs.cpp tests/test_spine.cpp \
            tests/test_adversarial.cpp tests/test_characters.cpp tests/test_adapt.cpp
TEST_OBJ := $(patsubst tests/%.cpp,$(BUILD)/tests/%.o,$(TEST_SRC))
INTERNAL_INC := $(wildcard tests/internal_*.inl)
EXAMPLE_HDR := examples/obj_io.hpp examples/bvh_io.hpp examples/svg.hpp examples/decimate.hpp

.PHONY: all run test bench eval fuzz shared clean format check-doctest
all: $(BUILD)/libskelfit.a $(BUILD)/libskelfit.so $(BUILD)/skelfit

shared: $(BUILD)/libskelfit.so

$(BUILD)/skelfit_impl.o: skelfit_impl.cpp skelfit.hpp
	@mkdir -p $(BUILD)
	$(CXX) $(CXXFLAGS) $(LIBFLAGS) -DSKELFIT_SHARED_BUILD -fvisibility=hidden -c $< -o $@

$(BUILD)/libskelfit.a: $(LIB_OBJ)
	ar rcs $@ $^

$(BUILD)/libskelfit.so: $(LIB_OBJ)
	$(CXX) -shared $(LDFLAGS) $^ -o $@

$(BUILD)/skelfit: examples/skelfit_cli.cpp $(EXAMPLE_HDR) skelfit.hpp $(BUILD)/libskelfit.a
	$(CXX) $(CXXFLAGS) -I. $< $(BUILD)/libskelfit.a $(LDFLAGS) -o $@

$(BUILD)/synth.o: tests/synth.cpp tests/synth.hpp
	@mkdir -p $(BUILD)
	$(CXX) $(CXXFLAGS) -I. -c $< -o $@

$(BUILD)/skelfit_synth: tests/synth_main.cpp $(SYNTH_OBJ) $(EXAMPLE_HDR)
	$(CXX) $(CXXFLAGS) -I. $< $(SYNTH_OBJ) $(LDFLAGS) -o $@

$(BUILD)/skelfit_eval: examples/eval.cpp $(EXAMPLE_HDR) skelfit.hpp $(SYNTH_OBJ) $(BUILD)/libskelfit.a
	$(CXX) $(CXXFLAGS) -I. $< $(SYNTH_OBJ) $(BUILD)/libskelfit.a $(LDFLAGS) -o $@

$(BUILD)/skelfit_bench: examples/bench.cpp tests/adversarial.hpp $(EXAMPLE_HDR) skelfit.hpp $(SYNTH_OBJ) $(BUILD)/libskelfit.a
	$(CXX) $(CXXFLAGS) -I. $< $(SYNTH_OBJ) $(BUILD)/libskelfit.a $(LDFLAGS) -o $@

$(BUILD)/tests/%.o: tests/%.cpp tests/synth.hpp tests/adversarial.hpp tests/test_util.hpp tests/test_data.hpp $(EXAMPLE_HDR) skelfit.hpp
	@mkdir -p $(BUILD)/tests
	$(CXX) $(CXXFLAGS) -I. -DSKELFIT_TOOL='"$(abspath $(BUILD)/skelfit)"' \
	  -DSKELFIT_MINIMAL='"$(abspath $(BUILD)/minimal)"' -DSKELFIT_CXX='"$(CXX)"' -DSKELFIT_CC='"$(CC)"' -c $< -o $@

$(BUILD)/skelfit_tests: $(TEST_OBJ) $(SYNTH_OBJ) $(BUILD)/libskelfit.a $(BUILD)/skelfit $(BUILD)/minimal
	$(CXX) $(TEST_OBJ) $(SYNTH_OBJ) $(BUILD)/libskelfit.a $(LDFLAGS) -o $@

# Unit tests of the library's internals: one translation unit that includes skelfit_impl.cpp.
$(BUILD)/skelfit_internal_tests: tests/internal_tests.cpp skelfit_impl.cpp skelfit.hpp $(INTERNAL_INC) tests/synth.hpp tests/adversarial.hpp $(SYNTH_OBJ)
	@mkdir -p $(BUILD)
	$(CXX) $(CXXFLAGS) -I. $< $(SYNTH_OBJ) $(LDFLAGS) -o $@

$(BUILD)/c99_check.o: tests/c99_check.c skelfit.hpp
	@mkdir -p $(BUILD)
	$(CC) -std=c99 -pedantic -Wall -Wextra -Wconversion -Wshadow -Werror -I. -c $< -o $@

# The README's example in C, linked by the C driver with libm only; uninitialised locals filled with a pattern
# (gcc >= 12, clang) as MSVC debug builds do, so that a fit that read an output struct would fail its test.
PATTERN_INIT := $(shell $(CC) -ftrivial-auto-var-init=pattern -x c -c /dev/null -o /dev/null 2>/dev/null && \
                  echo -ftrivial-auto-var-init=pattern)
$(BUILD)/minimal: examples/minimal.c skelfit.hpp $(BUILD)/libskelfit.a
	$(CC) -std=c99 -pedantic -Wall -Wextra $(if $(filter 1,$(werror)),-Werror,) $(OPT) $(PATTERN_INIT) -I. $< \
	  $(BUILD)/libskelfit.a -lm $(LDFLAGS) -o $@

$(BUILD)/demo_human.obj: $(BUILD)/skelfit_synth
	$(BUILD)/skelfit_synth -o $@

run: $(BUILD)/skelfit $(BUILD)/demo_human.obj
	$(BUILD)/skelfit $(BUILD)/demo_human.obj

# The tests use doctest (Debian: doctest-dev); say so in one line instead of a compiler error.
check-doctest:
	@echo '#include <doctest/doctest.h>' | $(CXX) -E -x c++ - >/dev/null 2>&1 || \
	  { echo "make test needs doctest: sudo apt-get install -y doctest-dev"; exit 1; }

test: check-doctest $(BUILD)/skelfit_tests $(BUILD)/skelfit_internal_tests $(BUILD)/c99_check.o $(BUILD)/skelfit \
      $(BUILD)/libskelfit.so $(BUILD)/minimal
	@sh tests/run_tests.sh $(BUILD)

eval: $(BUILD)/skelfit_eval
	$(BUILD)/skelfit_eval

bench: $(BUILD)/skelfit_bench
	$(BUILD)/skelfit_bench

# make fuzz [seconds=60] [seed=1] [max_len=140000] [timeout=10]: seeds from tests/fuzz_seeds.cpp (real meshes
# when present). A unit that runs longer than `timeout` seconds is a failure (a slow input is a defect), kept as
# build/fuzz/timeout-*.
seconds ?= 60
seed ?= 1
max_len ?= 140000
timeout ?= 10
fuzz: $(SYNTH_OBJ)
	@mkdir -p build/fuzz/corpus build/fuzz/seeds
	clang++ -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -I. tests/fuzz_fit.cpp skelfit_impl.cpp -o build/fuzz/fuzz_fit
	$(CXX) -std=c++17 -O1 -I. tests/fuzz_seeds.cpp $(SYNTH_OBJ) -o build/fuzz/fuzz_seeds
	build/fuzz/fuzz_seeds build/fuzz/seeds
	build/fuzz/fuzz_fit -artifact_prefix=build/fuzz/ -max_total_time=$(seconds) -seed=$(seed) -max_len=$(max_len) \
	  -timeout=$(timeout) -rss_limit_mb=4096 -print_final_stats=1 build/fuzz/corpus build/fuzz/seeds

format:
	clang-format -i skelfit.hpp skelfit_impl.cpp examples/*.cpp examples/*.hpp tests/*.cpp tests/*.hpp tests/*.c

clean:
	rm -rf build

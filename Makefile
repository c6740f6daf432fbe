# The B21r navigation firmware: one Makefile for every target.
#
#   make            all binaries (build/bin/) and the link-time memory budget table
#   make test       every test; the last line is "tests: N passed, N failed"
#   make bench      the benchmarks (NAV_ROOMS, NAV_CAVES: the navigation benchmark's worlds)
#   make fuzz       the parsers under libFuzzer with ASan and UBSan, FUZZ_SECONDS each (default 60)
#   make install    PREFIX (default /usr/local), DESTDIR: binaries, configuration, systemd unit
#   make deploy     ROBOT=host: build, copy over ssh, install, restart the service (DRY_RUN=1)
#   make clean
#
# Every target that needs packages first runs tools/install-deps.sh, which
# installs what is missing and is silent when nothing is.
#
# The HAL is chosen at link time: b21r-fw links hal/linux; the unit tests link
# the doubles in tests/fakes and never hal/linux, so a HAL call nobody doubled
# fails to link instead of touching /dev.

CXX      ?= g++
BUILD    := build
PREFIX   ?= /usr/local
DESTDIR  ?=

# Quiet by default; `make V=1` shows the commands.
ifeq ($(V),1)
Q :=
else
Q := @
endif

# ---- flags ------------------------------------------------------------------
WARNINGS := -Wall -Wextra -Werror -Wshadow -Wconversion -Wsign-conversion \
            -Wcast-align -Wformat -Wformat-security -Wnull-dereference \
            -Wdouble-promotion -Wundef -Wold-style-cast \
            -Wduplicated-cond -Wlogical-op -Wredundant-decls
INCLUDES := -Ihal/include -Idrivers -Iapp -Ifirmware -Ilinker -Itools -isystem /usr/include/eigen3
# -ffp-contract=off: a * b + c stays two roundings on every target, so a
# fused multiply-add (an "fma" or -march= target one day) cannot change the
# results that the vector paths and the traces are checked to keep (GCC's
# C++ default would fuse where the CPU has FMA).
BASEFLAGS := -std=c++17 -O2 -g -ffp-contract=off -MMD -MP $(INCLUDES)
# The firmware: no exceptions, no RTTI, and Eigen's run-time allocation check
# armed (heap_lock() turns allocation off).
FW_CXXFLAGS   := $(BASEFLAGS) $(WARNINGS) -fno-exceptions -fno-rtti -DEIGEN_RUNTIME_NO_MALLOC
# Tests: CppUTest's leak detector on (its operator new is linked in); test
# sources get the new-macros through TestNewOverrides.h. CppUTest's macros do
# not pass the sign/old-style-cast checks, so test sources get a shorter list.
TEST_WARNINGS := -Wall -Wextra -Werror -Wshadow
TEST_PROD_CXXFLAGS := $(BASEFLAGS) $(WARNINGS) -DB21R_HOST_TEST
TEST_CXXFLAGS := $(BASEFLAGS) $(TEST_WARNINGS) -DB21R_HOST_TEST -Itests -include tests/TestNewOverrides.h
TEST_LIBS := -lCppUTestExt -lCppUTest -lpthread
# OpenCV: a test and benchmark dependency only (differential tests of the
# vision operators, and the composition the benchmarks compare against).
OPENCV_INCLUDES := -isystem /usr/include/opencv4
OPENCV_LIBS := -lopencv_ximgproc -lopencv_imgcodecs -lopencv_imgproc -lopencv_core

# The firmware's heap guard wraps the C allocators (see firmware/heap_guard.hpp).
HEAP_WRAP := -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=aligned_alloc,--wrap=posix_memalign
BUDGET_LD := $(BUILD)/linker/budget.ld
# b21r-sim's: the pools on a 2 MiB boundary (linker/budget.ld.in).
BUDGET_SIM_LD := $(BUILD)/linker/budget-sim.ld

# ---- sources ------------------------------------------------------------------
find_cpp = $(shell find $(1) -name '*.cpp' 2>/dev/null | LC_ALL=C sort)

HAL_COMMON_SRC := $(call find_cpp,hal/common)
HAL_LINUX_SRC  := $(call find_cpp,hal/linux)
# The Linux HAL's device side (the rFLEX serial port, the real clock, the
# camera) is what the simulation HAL replaces; its host side (console, log, panic, signals)
# serves the simulator as well.
HAL_LINUX_DEVICE_SRC := hal/linux/serial_termios.cpp hal/linux/clock_posix.cpp $(wildcard hal/linux/camera_*.cpp)
HAL_LINUX_HOST_SRC := $(filter-out $(HAL_LINUX_DEVICE_SRC),$(HAL_LINUX_SRC))
HAL_SIM_SRC    := $(call find_cpp,hal/sim)
# Recording and replay (hal/record.hpp): the recorder and its tap, linked
# into b21r-fw and b21r-sim; the replay HAL, linked into b21r-replay.
HAL_RECORD_TAP_SRC := hal/record/tap.cpp
HAL_RECORDER_SRC   := $(filter-out $(HAL_RECORD_TAP_SRC),$(call find_cpp,hal/record))
HAL_REPLAY_SRC     := $(call find_cpp,hal/replay)
DRIVERS_SRC    := $(call find_cpp,drivers)
APP_SRC        := $(call find_cpp,app)
FW_MAIN_SRC    := firmware/main.cpp
# b21r-sim's composition root: its main and its outputs (--trace, --out).
SIM_MAIN_SRC   := firmware/main_sim.cpp firmware/main_sim_outputs.cpp
FW_GUARD_SRC   := firmware/heap_guard.cpp
REPLAY_MAIN_SRC := firmware/main_replay.cpp
FW_CORE_SRC    := $(filter-out $(FW_MAIN_SRC) $(SIM_MAIN_SRC) $(FW_GUARD_SRC) $(REPLAY_MAIN_SRC),$(call find_cpp,firmware))
PORTABLE_SRC   := $(FW_CORE_SRC) $(DRIVERS_SRC) $(APP_SRC) $(HAL_COMMON_SRC)
# The simulated B21r (world, kinematics, sonar, the rFLEX device side): host
# code in tools/sim, linked into b21r-robot, b21r-sim, the tests and benchmarks.
SIM_SRC        := $(call find_cpp,tools/sim)
RFLEX_DUMP_SRC := $(call find_cpp,tools/rflex_dump)
ROBOT_SRC      := $(call find_cpp,tools/b21r_robot)
WORLDGEN_SRC   := $(call find_cpp,tools/worldgen)

TEST_MAIN_SRC    := tests/AllTests.cpp
TEST_SUPPORT_SRC := $(call find_cpp,tests/support)
TEST_FAKES_SRC   := $(call find_cpp,tests/fakes)
UNIT_TEST_SRC    := $(filter-out tests/unit/sim/%,$(call find_cpp,tests/unit))
SIM_TEST_SRC     := $(call find_cpp,tests/unit/sim)
HAL_TEST_SRC     := $(call find_cpp,tests/hal_linux)
INTEGRATION_TEST_SRC := $(call find_cpp,tests/integration)
OPENCV_TEST_SRC  := $(call find_cpp,tests/opencv)
SIM_HAL_TEST_SRC := $(call find_cpp,tests/sim_hal)
VISION_TOOL_SRC  := $(call find_cpp,tools/vision)
SYSTEM_TEST_SRC  := $(call find_cpp,tests/system)
BENCH_MISSION_SRC := $(call find_cpp,tests/bench/mission)
BENCH_SRC        := $(filter-out $(BENCH_MISSION_SRC),$(call find_cpp,tests/bench))
# The fuzz targets (see "fuzzing" below); make test replays their corpus.
FUZZ_SRC         := $(wildcard tests/fuzz/fuzz_*.cpp)
FUZZ_NAMES       := $(patsubst tests/fuzz/fuzz_%.cpp,%,$(FUZZ_SRC))
# What the targets reach beyond app/, drivers/ and tools/sim: the parameter table.
FUZZ_FW_SRC      := firmware/parameters.cpp firmware/config_writer.cpp
FUZZ_REPLAY_MAIN := tests/fuzz/replay/replay_main.cpp

fw_obj   = $(patsubst %.cpp,$(BUILD)/obj/fw/%.o,$(1))
test_obj = $(patsubst %.cpp,$(BUILD)/obj/test/%.o,$(1))

BIN := $(BUILD)/bin
FIRMWARE := $(BIN)/b21r-fw
SIMULATOR := $(BIN)/b21r-sim
UNIT_TESTS := $(BUILD)/test/unit_tests
HAL_TESTS := $(BUILD)/test/hal_linux_tests
SYSTEM_TESTS := $(BUILD)/test/system_tests
HEAP_PROBE := $(BUILD)/test/heap_guard_probe
INTEGRATION_TESTS := $(BUILD)/test/integration_tests
SIM_TESTS := $(BUILD)/test/sim_tests
OPENCV_TESTS := $(BUILD)/test/opencv_tests
SIM_HAL_TESTS := $(BUILD)/test/sim_hal_tests
VISION_TOOL := $(BIN)/b21r-vision
BENCH := $(BUILD)/bench/b21r-bench
BENCH_MISSION := $(BUILD)/bench/b21r-bench-mission
RFLEX_DUMP := $(BIN)/rflex-dump
# (Not ROBOT: that is make deploy's robot, ROBOT=host.)
ROBOT_TOOL := $(BIN)/b21r-robot
WORLDGEN := $(BIN)/b21r-worldgen
REPLAY := $(BIN)/b21r-replay
FUZZ_REPLAYS := $(patsubst %,$(BUILD)/test/fuzz_replay_%,$(FUZZ_NAMES))
# A tool or test binary exists once its sources do.
TOOLS := $(if $(RFLEX_DUMP_SRC),$(RFLEX_DUMP)) $(if $(ROBOT_SRC),$(ROBOT_TOOL)) $(SIMULATOR) \
         $(if $(VISION_TOOL_SRC),$(VISION_TOOL)) $(if $(WORLDGEN_SRC),$(WORLDGEN)) $(if $(HAL_REPLAY_SRC),$(REPLAY))
TEST_BINARIES := $(UNIT_TESTS) $(if $(SIM_TEST_SRC),$(SIM_TESTS)) $(HAL_TESTS) $(SYSTEM_TESTS) \
                 $(if $(INTEGRATION_TEST_SRC),$(INTEGRATION_TESTS)) $(if $(OPENCV_TEST_SRC),$(OPENCV_TESTS)) \
                 $(if $(SIM_HAL_TEST_SRC),$(SIM_HAL_TESTS))

.PHONY: all test bench fuzz fuzz-deps install deploy clean deps demo
.DEFAULT_GOAL := all

all: $(FIRMWARE) $(TOOLS)

deps:
	@tools/install-deps.sh

# ---- compiling ------------------------------------------------------------------
$(BUILD)/obj/fw/%.o: %.cpp | deps
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $<")
	$(Q)$(CXX) $(FW_CXXFLAGS) -c $< -o $@

# Production code compiled for the host tests: same warnings, but exceptions
# stay on so a test double of hal::panic can throw back into the test.
$(BUILD)/obj/test/%.o: %.cpp | deps
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $< (host test)")
	$(Q)$(CXX) $(if $(filter tests/%,$<),$(TEST_CXXFLAGS),$(TEST_PROD_CXXFLAGS)) -c $< -o $@

# Host programs under tests/ built with the firmware's flags (the heap probe,
# the benchmarks) also see the test support headers.
$(BUILD)/obj/fw/tests/%.o: FW_CXXFLAGS += -Itests

$(BUDGET_LD): linker/budget.ld.in linker/memory_budget.h
	@mkdir -p $(@D)
	$(Q)$(CXX) -E -P -x c -Ilinker $< -o $@

$(BUDGET_SIM_LD): linker/budget.ld.in linker/memory_budget.h
	@mkdir -p $(@D)
	$(Q)$(CXX) -E -P -x c -Ilinker -DFW_STATIC_ALIGN=0x200000 $< -o $@

# ---- the firmware ---------------------------------------------------------------
# The recording tap interposes the device HAL at link time: -Wl,--wrap for
# every symbol its HAL_TAP lines name (hal/record/tap.cpp explains).
TAP_SYMBOLS := $(shell sed -n 's/^HAL_TAP.[^"]*"\([^"]*\)".*/\1/p' $(HAL_RECORD_TAP_SRC) 2>/dev/null)
TAP_WRAP    := $(foreach symbol,$(TAP_SYMBOLS),-Wl,--wrap=$(symbol))
HAL_RECORD_SRC := $(HAL_RECORDER_SRC) $(HAL_RECORD_TAP_SRC)

FIRMWARE_OBJ := $(call fw_obj,$(FW_MAIN_SRC) $(FW_GUARD_SRC) $(PORTABLE_SRC) $(HAL_LINUX_SRC) $(HAL_RECORD_SRC))

$(FIRMWARE): $(FIRMWARE_OBJ) $(BUDGET_LD) tools/budget-report.sh
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $(FIRMWARE_OBJ) -Wl,-T,$(BUDGET_LD) -Wl,-Map,$@.map $(HEAP_WRAP) $(TAP_WRAP)
	@tools/budget-report.sh $@

# ---- the simulator: the same firmware on the simulation HAL ----------------------
# hal/sim replaces the serial port and the clock; the console, log, panic and
# signals stay the Linux ones. The simulated robot (tools/sim) is linked in.
# b21r-sim's firmware, simulated robot and main are compiled a second time
# for link-time optimization (their own objects, under obj/lto: the other
# binaries link the plain ones), which inlines across the files: the lab's
# mission 1.062x faster (paired runs), the same traces and recordings (the
# same IEEE operations: -ffp-contract=off holds per function). The HAL, the
# recording tap and the heap guard stay plain objects: the tap interposes
# the HAL with -Wl,--wrap, which sees only calls between object files, and
# inside one link-time-optimized unit the firmware's calls of the simulation
# HAL bypassed it (the recording diverged at its second record; that build
# was 1.087x).
lto_obj = $(patsubst %.cpp,$(BUILD)/obj/lto/%.o,$(1))
SIM_LTO_SRC := $(SIM_MAIN_SRC) $(PORTABLE_SRC) $(SIM_SRC)
SIMULATOR_OBJ := $(call lto_obj,$(SIM_LTO_SRC)) \
                 $(call fw_obj,$(FW_GUARD_SRC) $(HAL_SIM_SRC) $(HAL_LINUX_HOST_SRC) $(HAL_RECORD_SRC))
# (2: the machines' cores; the link's partitions are compiled in parallel.)
LTO_FLAGS := -flto=2
$(BUILD)/obj/lto/%.o: %.cpp | deps
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $< (lto)")
	$(Q)$(CXX) $(FW_CXXFLAGS) $(LTO_FLAGS) -c $< -o $@

$(BUILD)/obj/fw/firmware/main_sim.o $(BUILD)/obj/fw/firmware/main_sim_outputs.o: FW_CXXFLAGS += -Ihal/sim
$(call lto_obj,$(SIM_MAIN_SRC)): FW_CXXFLAGS += -Ihal/sim

# The navigation, the drivers and the simulated robot at -O3 (in every binary
# that links them): their loops (the plan's search and cost map, the sonar's
# cones, the rays) take 5 % fewer instructions than at -O2 (the walled lab's
# run, callgrind: 332.0 M to 315.0 M), with the same results (no
# -ffast-math: the same IEEE operations, the traces byte-identical).
$(call fw_obj,$(APP_SRC) $(DRIVERS_SRC) $(SIM_SRC)) $(call lto_obj,$(APP_SRC) $(DRIVERS_SRC) $(SIM_SRC)): FW_CXXFLAGS += -O3

# Linked statically: a run of b21r-sim is often a few hundredths of a
# second (nav_bench's hundreds of them, b21r-bench-mission's speed rows), and
# the dynamic loader's relocations of libstdc++ were a third of the 10 ms its
# start took (measured: 10 ms of CPU time to 5).
SIM_LDFLAGS := -static $(LTO_FLAGS) -O3
# 2 MiB segment alignment: the pools' 2 MiB boundary (budget-sim.ld) then
# stays inside the one read-write segment (a segment of its own, with no
# file bytes, made valgrind drop the binary's symbols).
SIM_LDFLAGS += -Wl,-z,max-page-size=0x200000

$(SIMULATOR): $(SIMULATOR_OBJ) $(BUDGET_SIM_LD)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $(SIMULATOR_OBJ) $(SIM_LDFLAGS) -Wl,-T,$(BUDGET_SIM_LD) -Wl,-Map,$@.map $(HEAP_WRAP) $(TAP_WRAP)

# ---- the replay: the same firmware on a recording ----------------------------------
# hal/replay answers the device HAL from the file; panic and the log sink are
# the Linux ones. A desk tool: no link-time budget (its file buffers are big).
REPLAY_OBJ := $(call fw_obj,$(REPLAY_MAIN_SRC) $(FW_GUARD_SRC) $(PORTABLE_SRC) $(HAL_REPLAY_SRC) \
                            hal/linux/panic_linux.cpp hal/linux/log_sink_posix.cpp)

$(BUILD)/obj/fw/firmware/main_replay.o: FW_CXXFLAGS += -Ihal/replay

$(REPLAY): $(REPLAY_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $(REPLAY_OBJ) $(HEAP_WRAP)

# ---- tools ------------------------------------------------------------------------
# Static archives, so a tool pulls in only the members it uses.
LIB := $(BUILD)/lib
$(LIB)/libdrivers.a: $(call fw_obj,$(DRIVERS_SRC))
$(LIB)/libapp.a: $(call fw_obj,$(APP_SRC))
$(LIB)/libsim.a: $(call fw_obj,$(SIM_SRC))
$(LIB)/libhal_common.a: $(call fw_obj,$(HAL_COMMON_SRC))
$(LIB)/%.a:
	@mkdir -p $(@D)
	@rm -f $@
	$(Q)ar rcs $@ $^

TOOL_RUNTIME := $(call fw_obj,hal/linux/panic_linux.cpp) $(LIB)/libhal_common.a

$(RFLEX_DUMP): $(call fw_obj,$(RFLEX_DUMP_SRC)) $(LIB)/libdrivers.a $(TOOL_RUNTIME)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^

# b21r-vision: the vision pipeline on image files, and the firmware's own
# capture path on a device (hal/linux's camera).
$(VISION_TOOL): $(call fw_obj,$(VISION_TOOL_SRC)) $(LIB)/libapp.a $(LIB)/libdrivers.a $(LIB)/libhal_linux.a $(TOOL_RUNTIME)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^

$(LIB)/libhal_linux.a: $(call fw_obj,$(filter-out hal/linux/panic_linux.cpp,$(HAL_LINUX_SRC)))

$(ROBOT_TOOL): $(call fw_obj,$(ROBOT_SRC)) $(LIB)/libsim.a $(LIB)/libapp.a $(TOOL_RUNTIME)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ -lutil

# b21r-worldgen: the navigation benchmark's seeded rooms and fields.
$(WORLDGEN): $(call fw_obj,$(WORLDGEN_SRC)) $(LIB)/libsim.a $(LIB)/libapp.a $(TOOL_RUNTIME)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^

# ---- tests ------------------------------------------------------------------------
UNIT_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(TEST_FAKES_SRC) $(UNIT_TEST_SRC) $(PORTABLE_SRC))
# The simulator's own tests: tools/sim on the test doubles, nothing of the
# firmware's drivers (the simulator must stand on its own, an independent
# witness of the rFLEX protocol); app/ for the camera model the simulated
# camera renders through, as the issue asks.
SIM_TEST_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(TEST_FAKES_SRC) $(SIM_TEST_SRC) $(SIM_SRC) $(APP_SRC) $(HAL_COMMON_SRC))
# The integration tests run the real drivers on the real Linux HAL against
# the real tools (b21r-robot on a pty).
INTEGRATION_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(INTEGRATION_TEST_SRC) $(DRIVERS_SRC) $(HAL_LINUX_SRC) $(HAL_COMMON_SRC))
HAL_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(HAL_TEST_SRC) $(HAL_LINUX_SRC) $(HAL_COMMON_SRC))
# The system tests read and alter recordings with the format's own code.
SYSTEM_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(SYSTEM_TEST_SRC) hal/common/recording_format.cpp)
HEAP_PROBE_OBJ := $(call fw_obj,tests/probes/heap_guard_probe.cpp $(FW_GUARD_SRC) hal/linux/panic_linux.cpp $(HAL_COMMON_SRC))

$(UNIT_TESTS): $(UNIT_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(TEST_LIBS)

$(HAL_TESTS): $(HAL_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(TEST_LIBS) -lutil

$(SYSTEM_TESTS): $(SYSTEM_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(TEST_LIBS) -lutil

# The OpenCV differential tests: the project's operators beside OpenCV's.
OPENCV_TEST_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(TEST_FAKES_SRC) $(OPENCV_TEST_SRC) $(APP_SRC) $(DRIVERS_SRC) $(HAL_COMMON_SRC))
$(BUILD)/obj/test/tests/opencv/%.o: TEST_CXXFLAGS += $(OPENCV_INCLUDES)

$(OPENCV_TESTS): $(OPENCV_TEST_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(OPENCV_LIBS) $(TEST_LIBS)

# The simulation HAL's camera on the fake clock and the other fakes (the
# camera fake would clash with it, so it is left out).
SIM_HAL_TEST_OBJ := $(call test_obj,$(TEST_MAIN_SRC) $(TEST_SUPPORT_SRC) $(SIM_HAL_TEST_SRC) hal/sim/camera_sim.cpp \
                    $(filter-out tests/fakes/camera_fake.cpp,$(TEST_FAKES_SRC)) $(HAL_COMMON_SRC))

$(BUILD)/obj/test/tests/sim_hal/%.o: TEST_CXXFLAGS += -Ihal/sim

$(SIM_HAL_TESTS): $(SIM_HAL_TEST_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(TEST_LIBS)

$(SIM_TESTS): $(SIM_TEST_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(TEST_LIBS)

$(INTEGRATION_TESTS): $(INTEGRATION_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(TEST_LIBS) -lutil

$(HEAP_PROBE): $(HEAP_PROBE_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(HEAP_WRAP)

# Every test binary and shell check, then one summary line. The system tests
# run the real binaries, so those are built first.
test: $(TEST_BINARIES) $(FIRMWARE) $(TOOLS) $(HEAP_PROBE) $(BUDGET_LD) $(FUZZ_REPLAYS)
	@CXX="$(CXX)" BUDGET_LD="$(BUDGET_LD)" B21R_BIN="$(BIN)" B21R_TEST_BIN="$(BUILD)/test" \
	  tools/run-tests.sh $(TEST_BINARIES) -- $(sort $(wildcard tests/shell/*.sh))

# ---- the demo ---------------------------------------------------------------------
# The simulated B21r in the default lab: localizes, drives to the goal, and
# writes its telemetry, trace, grids and the three plots (Figures 5.16-5.18)
# into build/demo/ (tools/demo.sh prints the summary).
DEMO_DIR := $(BUILD)/demo
demo: deps $(SIMULATOR)
	@tools/demo.sh $(SIMULATOR) $(DEMO_DIR)

# ---- benchmarks ---------------------------------------------------------------------
# The benchmarks link archives, so each pulls in only what it measures (no
# device HAL): the fake clock stands in for time.
BENCH_OBJ := $(call fw_obj,$(BENCH_SRC) firmware/superloop.cpp tests/fakes/clock_fake.cpp hal/linux/panic_linux.cpp) \
             $(LIB)/libsim.a $(LIB)/libapp.a $(LIB)/libdrivers.a $(LIB)/libhal_common.a
# The benchmarks compare the vision pipeline with an OpenCV composition.
$(BUILD)/obj/fw/tests/bench/%.o: FW_CXXFLAGS += $(OPENCV_INCLUDES) -fexceptions -frtti

$(BENCH): $(BENCH_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(OPENCV_LIBS)

# The whole firmware's figures (issue 7): the firmware on the simulation HAL
# in-process, linked as b21r-sim is but with the benchmark registry for a
# main, and the built binaries run as a user runs them.
BENCH_MISSION_OBJ := $(call fw_obj,$(BENCH_MISSION_SRC) tests/bench/bench_main.cpp tests/support/run_command.cpp $(FW_GUARD_SRC) $(PORTABLE_SRC) $(HAL_RECORDER_SRC) \
                     $(HAL_SIM_SRC) $(HAL_LINUX_HOST_SRC) $(SIM_SRC))
$(BUILD)/obj/fw/tests/bench/mission/%.o: FW_CXXFLAGS += -Ihal/sim

$(BENCH_MISSION): $(BENCH_MISSION_OBJ)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^ $(HEAP_WRAP)

# The navigation benchmark (issues 6 and 8): b21r-sim over the scenario suite
# and seeded rooms and fields, seed against best (tools/nav_bench.py; about
# 20 minutes on 2 cores at the defaults; NAV_ROOMS=20 NAV_CAVES=10 for a taste),
# then each option alone against the seed method on the suite and 30 rooms,
# then the crossing sweep of obstacles that move (tools/mover_sweep.py, 64 runs).
NAV_ROOMS ?= 200
NAV_CAVES ?= 100
# Each option beyond the thesis alone on top of the seed method (nav.opt.*).
NAV_OPTIONS ?= beyond_goal,sonar_model,camera_floor,planner,safety,enlarge,hysteresis,slow_near,slow_turning,mask,cost,fuse,lookahead
bench: $(BENCH) $(BENCH_MISSION) $(FIRMWARE) $(SIMULATOR) $(WORLDGEN)
	@$(BENCH)
	@B21R_BIN="$(BIN)" $(BENCH_MISSION)
	@tools/nav_bench.py --bin $(BIN) --out $(BUILD)/bench/nav --rooms $(NAV_ROOMS) --caves $(NAV_CAVES)
	@tools/nav_bench.py --bin $(BIN) --out $(BUILD)/bench/nav-options --rooms 30 --caves 0 --methods seed \
	  --options $(NAV_OPTIONS)
	@tools/mover_sweep.py --bin $(BIN) --out $(BUILD)/bench/movers

# ---- fuzzing ----------------------------------------------------------------------
# The parsers that take outside input (world files, --config files, the rFLEX
# byte stream, console lines, camera frames) as libFuzzer targets,
# tests/fuzz/fuzz_NAME.cpp, each with its seed corpus in tests/fuzz/corpus/NAME.
# make fuzz builds them with clang's libFuzzer, AddressSanitizer and
# UndefinedBehaviorSanitizer and runs each FUZZ_SECONDS (tools/run-fuzz.sh:
# the corpus grows in build/fuzz/corpus, a crash lands in build/fuzz/crashes
# and fails the target). make test replays the committed corpus through the
# same targets, linked with the ordinary build (tests/fuzz/replay).
FUZZ_CXX     ?= clang++
FUZZ_SECONDS ?= 60

$(BUILD)/test/fuzz_replay_%: $(call fw_obj,tests/fuzz/fuzz_%.cpp $(FUZZ_REPLAY_MAIN) $(FUZZ_FW_SRC)) \
                             $(LIB)/libsim.a $(LIB)/libapp.a $(LIB)/libdrivers.a $(TOOL_RUNTIME)
	@mkdir -p $(@D)
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(CXX) -o $@ $^

FUZZ_DIR   := $(BUILD)/fuzz
# (clang's constexpr step limit is lower than g++'s: the colour classes'
# table, app/vision/classify.cpp, is built at compile time.)
FUZZ_FLAGS := -std=c++17 -O1 -g $(INCLUDES) -Itests -fno-omit-frame-pointer -fconstexpr-steps=100000000 \
              -fsanitize=address,undefined -fno-sanitize-recover=undefined
FUZZ_CODE_SRC := $(APP_SRC) $(DRIVERS_SRC) $(SIM_SRC) $(HAL_COMMON_SRC) $(FUZZ_FW_SRC) hal/linux/panic_linux.cpp
FUZZ_CODE_OBJ := $(patsubst %.cpp,$(FUZZ_DIR)/obj/%.o,$(FUZZ_CODE_SRC))
FUZZ_BINS  := $(patsubst %,$(FUZZ_DIR)/fuzz_%,$(FUZZ_NAMES))

fuzz-deps:
	@tools/install-deps.sh --fuzz

$(FUZZ_DIR)/obj/%.o: %.cpp | fuzz-deps
	@mkdir -p $(@D)
	@$(if $(Q),echo "  CXX     $< (fuzz)")
	$(Q)$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_DIR)/libcode.a: $(FUZZ_CODE_OBJ)
	$(Q)rm -f $@ && ar rcs $@ $^

$(FUZZ_DIR)/fuzz_%: $(FUZZ_DIR)/obj/tests/fuzz/fuzz_%.o $(FUZZ_DIR)/libcode.a
	@$(if $(Q),echo "  LINK    $@")
	$(Q)$(FUZZ_CXX) $(FUZZ_FLAGS) -fsanitize=fuzzer -o $@ $^

# The targets' objects are kept (make would delete them as intermediates of
# the pattern rules, and say so after make test's summary line, which must
# stay the last).
.SECONDARY: $(patsubst %,$(FUZZ_DIR)/obj/tests/fuzz/fuzz_%.o,$(FUZZ_NAMES)) \
            $(call fw_obj,$(FUZZ_SRC) $(FUZZ_REPLAY_MAIN))

fuzz: $(FUZZ_BINS)
	@tools/run-fuzz.sh $(FUZZ_DIR) $(FUZZ_SECONDS) $(FUZZ_NAMES)

# ---- installing ---------------------------------------------------------------------
# The binaries; the default configuration, generated by the firmware from its
# own parameter table (b21r-fw --print-config) so it cannot drift from it; the
# device environment file; and the systemd unit with the installed paths. The
# unit goes where systemd looks for local units (/usr/local/lib/systemd/system
# is on its search path). Configuration in SYSCONFDIR is installed only when
# absent, so an operator's edits survive an upgrade; the pristine defaults are
# always in DATADIR/b21r.
BINDIR         ?= $(PREFIX)/bin
SYSCONFDIR     ?= $(if $(filter /usr,$(PREFIX)),/etc,$(PREFIX)/etc)
DATADIR        ?= $(PREFIX)/share
SYSTEMDUNITDIR ?= $(PREFIX)/lib/systemd/system
FW_CONF        := $(BUILD)/etc/b21r-fw.conf

$(FW_CONF): $(FIRMWARE)
	@mkdir -p $(@D)
	$(Q)$(FIRMWARE) --print-config > $@.tmp && mv $@.tmp $@

# $(call install-files,ROOT): the layout under ROOT (DESTDIR, or deploy's stage).
define install-files
	@echo "  INSTALL $(1)$(BINDIR), $(1)$(SYSCONFDIR)/b21r, $(1)$(DATADIR)/b21r, $(1)$(SYSTEMDUNITDIR)"
	$(Q)install -d $(1)$(BINDIR) $(1)$(SYSCONFDIR)/b21r $(1)$(DATADIR)/b21r $(1)$(SYSTEMDUNITDIR)
	$(Q)install -m 0755 $(FIRMWARE) $(TOOLS) $(1)$(BINDIR)/
	$(Q)install -m 0644 $(FW_CONF) tools/systemd/b21r-fw.env $(1)$(DATADIR)/b21r/
	$(Q)install -m 0755 tools/plots/plot_run.py $(1)$(DATADIR)/b21r/
	$(Q)for f in b21r-fw.conf b21r-fw.env; do \
	  if [ -e $(1)$(SYSCONFDIR)/b21r/$$f ]; then \
	    cmp -s $(1)$(SYSCONFDIR)/b21r/$$f $(1)$(DATADIR)/b21r/$$f || \
	      echo "  KEPT    $(1)$(SYSCONFDIR)/b21r/$$f (the new defaults are in $(DATADIR)/b21r/$$f)"; \
	  else install -m 0644 $(1)$(DATADIR)/b21r/$$f $(1)$(SYSCONFDIR)/b21r/$$f; fi; \
	done
	$(Q)sed -e 's|@BINDIR@|$(BINDIR)|g' -e 's|@SYSCONFDIR@|$(SYSCONFDIR)|g' tools/systemd/b21r-fw.service.in \
	  > $(1)$(SYSTEMDUNITDIR)/b21r-fw.service && chmod 0644 $(1)$(SYSTEMDUNITDIR)/b21r-fw.service
endef

install: $(FIRMWARE) $(TOOLS) $(FW_CONF)
	$(call install-files,$(DESTDIR))

# make deploy ROBOT=host: build, lay the install out in a stage, copy it to
# the robot over ssh, install it there and restart the service
# (tools/deploy.sh). No credentials here: ssh uses the operator's keys and
# ~/.ssh/config. DRY_RUN=1 prints the ssh and scp commands instead.
DEPLOY_STAGE := $(BUILD)/deploy/root
ifneq ($(filter deploy,$(MAKECMDGOALS)),)
ifeq ($(strip $(ROBOT)),)
$(error make deploy needs the robot: make deploy ROBOT=host (an ssh destination: host, user@host or a ~/.ssh/config alias; DRY_RUN=1 prints the commands))
endif
endif

deploy: $(FIRMWARE) $(TOOLS) $(FW_CONF)
	$(Q)rm -rf $(DEPLOY_STAGE)
	$(call install-files,$(DEPLOY_STAGE))
	$(Q)DRY_RUN="$(DRY_RUN)" tools/deploy.sh "$(ROBOT)" $(DEPLOY_STAGE) $(SYSCONFDIR)

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD)/obj $(BUILD)/fuzz/obj -name '*.d' 2>/dev/null)

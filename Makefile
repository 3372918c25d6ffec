# SPDX-License-Identifier: MIT
# Tire-force model: core library, host tools, tests, figures.
# Out-of-tree: everything is built under $(BUILD). See README "Build".

BUILD ?= build
CC ?= cc
ARM_CC ?= arm-none-eabi-gcc
GNUPLOT ?= gnuplot

WARNINGS := -std=c99 -pedantic -Wall -Wextra -Wconversion -Wdouble-promotion -Wfloat-equal \
            -Wshadow -Wcast-align -Wundef -Wstrict-prototypes -Werror
OPT ?= -O2 -g
CFLAGS_ALL = $(WARNINGS) $(OPT) -MMD -MP -Icore -Igen -Itools -Itests $(CFLAGS)
ARM_FLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffreestanding

CORE_SRC := $(wildcard core/*.c)
# The committed model: part of the product library, never of the tools that generate it.
GEN_SRC := gen/tire_lssvm_model.c
TOOL_SRC := tools/cli.c tools/rig.c tools/scenario.c
TEST_SRC := $(wildcard tests/*.c)

# Two numeric variants of everything: f32 (float, the product) and f64 (double, the reference).
f32_DEF := -DTIRE_REAL_DOUBLE=0
f64_DEF := -DTIRE_REAL_DOUBLE=1

objs = $(patsubst %.c,$(BUILD)/$(1)/%.o,$(2))

.PHONY: all test figures gen gen-check cross-core clean help
.DEFAULT_GOAL := all

all: $(BUILD)/tire-sim $(BUILD)/f64/tire-sim $(BUILD)/tire-datagen $(BUILD)/tire-train $(BUILD)/tire-dbc $(BUILD)/tirenode $(BUILD)/tireplay $(BUILD)/tire-candecode $(BUILD)/test-dbc $(BUILD)/test-core-f32 $(BUILD)/test-core-f64

help:
	@echo "make all | test | figures | gen | gen-check | cross-core | clean   (BUILD=$(BUILD))"

$(BUILD)/f32/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(f32_DEF) -c $< -o $@

$(BUILD)/f64/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(f64_DEF) -c $< -o $@

$(BUILD)/libtire-f32.a: $(call objs,f32,$(CORE_SRC) $(GEN_SRC))
	$(AR) rcs $@ $^
$(BUILD)/libtire-f64.a: $(call objs,f64,$(CORE_SRC) $(GEN_SRC))
	$(AR) rcs $@ $^
# Core without the generated model: what the generators link.
$(BUILD)/libtire-core-f64.a: $(call objs,f64,$(CORE_SRC))
	$(AR) rcs $@ $^

$(BUILD)/tire-sim: $(call objs,f32,tools/tire-sim.c $(TOOL_SRC)) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/f64/tire-sim: $(call objs,f64,tools/tire-sim.c $(TOOL_SRC)) $(BUILD)/libtire-f64.a
	$(CC) $(OPT) $^ -lm -o $@

# Host-only tools run over the double core: they produce data and tables.
$(BUILD)/tire-datagen: $(call objs,f64,tools/tire-datagen.c tools/cli.c tools/rng.c tools/sidewall.c) $(BUILD)/libtire-core-f64.a
	$(CC) $(OPT) $^ -lm -o $@

# The Linux SocketCAN port (float core, as on the vehicle).
$(BUILD)/tirenode: $(call objs,f32,port/linux-socketcan/tirenode.c tools/cli.c tools/can_options.c tools/candump.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/tireplay: $(call objs,f32,port/linux-socketcan/tireplay.c tools/scenario.c tools/can_options.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/tire-candecode: $(call objs,f32,tools/tire-candecode.c tools/candump.c tools/can_options.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@

$(BUILD)/tire-dbc: $(call objs,f64,tools/tire-dbc.c tools/can_options.c) $(BUILD)/libtire-core-f64.a
	$(CC) $(OPT) $^ -o $@

TRAIN_SRC := tools/tire-train.c tools/train-options.c tools/train-emit.c tools/train-report.c tools/cli.c tools/rng.c \
             tools/dataset.c tools/linalg.c tools/lssvm.c tools/swarm.c
# The trainer's numerics: -O3 vectorises the axpy loops; no -ffast-math, no
# -march=native, so the same bytes come out on every x86-64 machine.
$(BUILD)/train/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(f64_DEF) -O3 -pthread -c $< -o $@
$(BUILD)/tire-train: $(patsubst %.c,$(BUILD)/train/%.o,$(TRAIN_SRC)) $(BUILD)/libtire-core-f64.a
	$(CC) $(OPT) -pthread $^ -lm -o $@

$(BUILD)/test-core-f32: $(call objs,f32,$(TEST_SRC) tools/rig.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/test-core-f64: $(call objs,f64,$(TEST_SRC) tools/rig.c) $(BUILD)/libtire-f64.a
	$(CC) $(OPT) $^ -lm -o $@

$(BUILD)/test-dbc: $(call objs,f32,tests/host/test_dbc.c tests/harness.c tools/can_options.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@

# Hardware-in-the-loop: the node on vcan0, inside User-Mode Linux where the
# kernel has no CAN, once on a quiet host and once beside a CPU-bound job
# (docs/can.md "Hardware-in-the-loop").
.PHONY: hil
hil: $(BUILD)/tirenode $(BUILD)/tireplay $(BUILD)/tire-candecode $(BUILD)/tire-sim
	BUILD=$(BUILD) bash tests/hil/run.sh

# ---------------------------------------------------------------- targets ---
# Cortex-M images (port/bare-metal): the unit tests, the golden scenario and
# the cost benchmark for the M4F (mps2-an386), and the same for an M3 without
# FPU (mps2-an385, soft float, fixed-point link in its firmware).
M4_FLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
M3_FLAGS := -mcpu=cortex-m3 -mthumb -mfloat-abi=soft
TARGET_CFLAGS := -std=c99 -O2 -g -ffunction-sections -fdata-sections -fstack-usage -Icore -Igen -Itools -Itests \
                 -Iport/bare-metal -I$(BUILD)/target
TARGET_LDFLAGS := -T port/bare-metal/mps2_an386.ld --specs=rdimon.specs -Wl,--gc-sections -lm
BM := port/bare-metal
FW_SRC := $(CORE_SRC) $(GEN_SRC) $(BM)/firmware.c $(BM)/mock_can.c $(BM)/startup.c
TARGET_TEST_SRC := $(CORE_SRC) $(GEN_SRC) $(TEST_SRC) tools/rig.c $(BM)/startup.c

$(BUILD)/target/golden_scenario.h: tools/scenarios/field_pass.csv
	@mkdir -p $(dir $@)
	awk -F, 'NR > 1 && $$1 !~ /^#/ && $$1 >= 2.0 && $$1 < 2.6 { n++; rows = rows sprintf("    {%d, %d, %s, %s, %s, %s},\n", int(($$1 - 2.0) * 1000 + 0.5) + 1, $$2, $$3, $$4, $$5, $$6) } \
	  END { print "/* generated from tools/scenarios/field_pass.csv, 2.0-2.6 s: tick, wheel, v, omega, load, pressure */"; \
	        print "typedef struct { unsigned tick; unsigned wheel; double v, omega, load, pressure; } golden_row_t;"; \
	        printf "#define GOLDEN_ROWS %dU\nstatic const golden_row_t golden_rows[GOLDEN_ROWS] = {\n%s};\n", n, rows }' $< >$@

$(BUILD)/target/test-core-m4.elf: $(TARGET_TEST_SRC) $(BM)/mps2_an386.ld
	@mkdir -p $(BUILD)/target/su-test
	cd $(BUILD)/target/su-test && $(ARM_CC) $(M4_FLAGS) $(TARGET_CFLAGS:-I%=-I$(CURDIR)/%) $(addprefix $(CURDIR)/,$(TARGET_TEST_SRC)) \
	    -T $(CURDIR)/$(BM)/mps2_an386.ld --specs=rdimon.specs -Wl,--gc-sections -lm -o $(CURDIR)/$@
$(BUILD)/target/golden-m4.elf: $(FW_SRC) $(BM)/golden_main.c $(BM)/port_mps2.c $(BUILD)/target/golden_scenario.h
	$(ARM_CC) $(M4_FLAGS) $(TARGET_CFLAGS) $(FW_SRC) $(BM)/golden_main.c $(BM)/port_mps2.c $(TARGET_LDFLAGS) -o $@
$(BUILD)/target/bench-m4.elf: $(FW_SRC) $(BM)/bench_main.c $(BM)/port_free.c $(BUILD)/target/golden_scenario.h
	$(ARM_CC) $(M4_FLAGS) $(TARGET_CFLAGS) -DMOCK_CAN_SILENT $(FW_SRC) $(BM)/bench_main.c $(BM)/port_free.c $(TARGET_LDFLAGS) -o $@
$(BUILD)/target/bench-m3.elf: $(FW_SRC) $(BM)/bench_main.c $(BM)/port_free.c $(BUILD)/target/golden_scenario.h
	$(ARM_CC) $(M3_FLAGS) $(TARGET_CFLAGS) -DMOCK_CAN_SILENT $(FW_SRC) $(BM)/bench_main.c $(BM)/port_free.c $(TARGET_LDFLAGS) -o $@
# The host build also prints the frames the peer plays (MOCK_CAN_LOG_RX): the
# input of the same scenario through tirenode --replay (tests/target/run_target.sh).
$(BUILD)/target/golden-host: $(FW_SRC:$(BM)/startup.c=) $(BM)/golden_main.c $(BM)/port_free.c $(BUILD)/target/golden_scenario.h
	$(CC) -std=c99 -O2 -DMOCK_CAN_LOG_RX -Icore -Igen -Iport/bare-metal -I$(BUILD)/target $(filter %.c,$^) -lm -o $@

# Cortex-M0 (QEMU microbit, nRF51: ARMv6-M, no FPU, no long multiply, 256 KiB
# flash, 16 KiB RAM; docs/fixed-point.md): the fixed-point suites (tests/main.c
# with TESTS_FIXED_ONLY, the double core as their reference) and their host
# twin, and the integer-only benchmark of the soil path (tests/target/run_m0.sh).
M0_FLAGS := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
M0_LDFLAGS := -T $(BM)/nrf51.ld --specs=rdimon.specs -Wl,--gc-sections
FIXED_TEST_SRC := tests/main.c tests/harness.c tests/test_fixed.c tests/test_terrain_q.c
# the images have no dependency files: the headers they read are listed
M0_HEADERS := $(wildcard core/*.h tests/*.h)
$(BUILD)/target/test-fixed-m0.elf: $(CORE_SRC) $(GEN_SRC) $(FIXED_TEST_SRC) $(BM)/startup_m0.c $(BM)/nrf51.ld $(M0_HEADERS)
	@mkdir -p $(dir $@)
	$(ARM_CC) $(M0_FLAGS) $(TARGET_CFLAGS) -DTIRE_REAL_DOUBLE=1 -DTESTS_FIXED_ONLY=1 $(filter %.c,$^) $(M0_LDFLAGS) -lm -o $@
$(BUILD)/target/bench-m0.elf: $(CORE_SRC) $(GEN_SRC) $(BM)/bench_fixed.c $(BM)/startup_m0.c $(BM)/nrf51.ld $(M0_HEADERS)
	@mkdir -p $(dir $@)
	$(ARM_CC) $(M0_FLAGS) $(TARGET_CFLAGS) $(filter %.c,$^) $(M0_LDFLAGS) -o $@
# The same benchmark on the M3 (soft float, long multiply, divide) and the
# M4F, for comparison: make bench-fixed.
$(BUILD)/target/bench-fixed-m3.elf: $(CORE_SRC) $(GEN_SRC) $(BM)/bench_fixed.c $(BM)/startup.c $(M0_HEADERS)
	$(ARM_CC) $(M3_FLAGS) $(TARGET_CFLAGS) $(filter %.c,$^) $(TARGET_LDFLAGS) -o $@
$(BUILD)/target/bench-fixed-m4.elf: $(CORE_SRC) $(GEN_SRC) $(BM)/bench_fixed.c $(BM)/startup.c $(M0_HEADERS)
	$(ARM_CC) $(M4_FLAGS) $(TARGET_CFLAGS) $(filter %.c,$^) $(TARGET_LDFLAGS) -o $@
$(BUILD)/test-fixed-f64: $(FIXED_TEST_SRC) $(BUILD)/libtire-f64.a $(M0_HEADERS)
	$(CC) $(WARNINGS) $(OPT) -Icore -Igen -Itools -Itests $(CFLAGS) $(f64_DEF) -DTESTS_FIXED_ONLY=1 $(filter %.c %.a,$^) -lm -o $@
M0_IMAGES := $(BUILD)/target/test-fixed-m0.elf $(BUILD)/target/bench-m0.elf

TARGET_IMAGES := $(BUILD)/target/test-core-m4.elf $(BUILD)/target/golden-m4.elf $(BUILD)/target/bench-m4.elf \
                 $(BUILD)/target/bench-m3.elf
.PHONY: cross test-target test-m0 size
cross: $(TARGET_IMAGES) $(BUILD)/target/golden-host $(M0_IMAGES) $(BUILD)/test-fixed-f64
test-target: cross
	BUILD=$(BUILD) bash tests/target/run_target.sh
test-m0: $(M0_IMAGES) $(BUILD)/test-fixed-f64
	BUILD=$(BUILD) ARM_CC=$(ARM_CC) bash tests/target/run_m0.sh
.PHONY: bench-fixed
bench-fixed: $(BUILD)/target/bench-m0.elf $(BUILD)/target/bench-fixed-m3.elf $(BUILD)/target/bench-fixed-m4.elf
	@for m in "microbit bench-m0" "mps2-an385 bench-fixed-m3" "mps2-an386 bench-fixed-m4"; do set -- $$m; echo "$$2 (QEMU -M $$1, -icount shift=0):"; \
	    qemu-system-arm -M $$1 -nographic -semihosting-config enable=on,target=native -icount shift=0 -kernel $(BUILD)/target/$$2.elf; done
size: cross
	BUILD=$(BUILD) bash tests/target/size.sh

# The host suite again under AddressSanitizer + UndefinedBehaviorSanitizer
# (float division by zero included), in its own build tree.
SAN_OPT := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined,float-divide-by-zero -fno-sanitize-recover=all
SAN_BINS := test-core-f32 test-core-f64 test-dbc tire-sim f64/tire-sim tire-datagen tire-train tire-dbc tirenode tireplay tire-candecode
.PHONY: sanitize-build sanitize
sanitize-build:
	$(MAKE) --no-print-directory BUILD=$(BUILD)/asan OPT="$(SAN_OPT)" $(addprefix $(BUILD)/asan/,$(SAN_BINS))
sanitize: sanitize-build
	BUILD=$(BUILD)/asan bash tests/sanitize.sh

# libFuzzer targets (tests/fuzz): bounded in make test, longer with FUZZ_SECONDS=600 make fuzz.
FUZZ_SECONDS ?= 60
# Soak: the node for SOAK_SECONDS under random faults on vcan0 (UML where needed).
SOAK_SECONDS ?= 120
.PHONY: soak
soak: $(BUILD)/tirenode $(BUILD)/tireplay $(BUILD)/tire-candecode
	BUILD=$(BUILD) UML_PASS_ENV=SOAK_SECONDS SOAK_SECONDS=$(SOAK_SECONDS) tests/hil/uml-run.sh --timeout $$(( $(SOAK_SECONDS) + 120 )) -- bash tests/hil/soak.sh

.PHONY: lint fuzz
lint:
	bash tests/lint/run.sh
fuzz:
	BUILD=$(BUILD) FUZZ_SECONDS=$(FUZZ_SECONDS) bash tests/fuzz/run.sh

# The README's test command.
test: all cross sanitize-build
	BUILD=$(BUILD) ARM_CC=$(ARM_CC) bash tests/run.sh

# Core as firmware: Cortex-M4F, freestanding, linked with -nostdlib (docs/porting.md "Files").
cross-core:
	BUILD=$(BUILD) ARM_CC=$(ARM_CC) bash tests/check_freestanding.sh

# Generated tables in gen/ (committed). The default model's exact recipe:
# data from tire-datagen (seed 1), HPSO-LSSVM with 64 support vectors, the
# trainer's default search (docs/training.md).
DATAGEN_ARGS := --samples 3000 --test-samples 1000 --seed 1
TRAIN_ARGS := --max-sv 64 --seed 1 --quiet

# gen_into(DIR): regenerate every table of gen/ into DIR.
define gen_into
	@mkdir -p $(1) $(BUILD)/data
	$(BUILD)/tire-datagen $(DATAGEN_ARGS) --out $(BUILD)/data/train.csv --test-out $(BUILD)/data/test.csv
	$(BUILD)/tire-train --data $(BUILD)/data/train.csv --test $(BUILD)/data/test.csv $(TRAIN_ARGS) --emit $(1)
	$(MAKE) --no-print-directory $(BUILD)/f64/tire-sim
	$(BUILD)/f64/tire-sim reference --out $(1)/tire_reference.h
	$(BUILD)/tire-dbc $(1)/tire.dbc
endef

gen: $(BUILD)/tire-datagen $(BUILD)/tire-train $(BUILD)/tire-dbc
	$(call gen_into,gen)

gen-check: $(BUILD)/tire-datagen $(BUILD)/tire-train $(BUILD)/tire-dbc
	$(call gen_into,$(BUILD)/gen-check)
	diff -u gen/tire_lssvm_model.c $(BUILD)/gen-check/tire_lssvm_model.c
	diff -u gen/tire_lssvm_vectors.h $(BUILD)/gen-check/tire_lssvm_vectors.h
	diff -u gen/tire_reference.h $(BUILD)/gen-check/tire_reference.h
	diff -u gen/tire.dbc $(BUILD)/gen-check/tire.dbc
	@echo "gen-check: gen/ reproduces"

figures: $(BUILD)/tire-sim
	BUILD=$(BUILD) GNUPLOT=$(GNUPLOT) bash tools/figures.sh

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# Benchmarks (not timed tests): one Markdown report, docs/benchmarks.md.
$(BUILD)/bench-core: $(call objs,f32,tools/bench-core.c tools/bench-lssvm-ref.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/bench-linalg: $(patsubst %.c,$(BUILD)/train/%.o,tools/bench-linalg.c tools/linalg.c tools/rng.c)
	$(CC) $(OPT) $^ -lm -o $@
.PHONY: bench
bench: all cross $(BUILD)/bench-core $(BUILD)/bench-linalg
	BUILD=$(BUILD) bash tools/bench.sh

# The README's main job: needs no CAN hardware.
.PHONY: demo
demo: $(BUILD)/tire-sim
	BUILD=$(BUILD) bash tools/demo.sh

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
TOOL_SRC := tools/cli.c tools/rig.c
TEST_SRC := $(wildcard tests/*.c)

# Two numeric variants of everything: f32 (float, the product) and f64 (double, the reference).
f32_DEF := -DTIRE_REAL_DOUBLE=0
f64_DEF := -DTIRE_REAL_DOUBLE=1

objs = $(patsubst %.c,$(BUILD)/$(1)/%.o,$(2))

.PHONY: all test figures gen gen-check cross-core clean help
.DEFAULT_GOAL := all

all: $(BUILD)/tire-sim $(BUILD)/f64/tire-sim $(BUILD)/tire-datagen $(BUILD)/test-core-f32 $(BUILD)/test-core-f64

help:
	@echo "make all | test | figures | gen | gen-check | cross-core | clean   (BUILD=$(BUILD))"

$(BUILD)/f32/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(f32_DEF) -c $< -o $@

$(BUILD)/f64/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(f64_DEF) -c $< -o $@

$(BUILD)/libtire-f32.a: $(call objs,f32,$(CORE_SRC))
	$(AR) rcs $@ $^
$(BUILD)/libtire-f64.a: $(call objs,f64,$(CORE_SRC))
	$(AR) rcs $@ $^

$(BUILD)/tire-sim: $(call objs,f32,tools/tire-sim.c $(TOOL_SRC)) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/f64/tire-sim: $(call objs,f64,tools/tire-sim.c $(TOOL_SRC)) $(BUILD)/libtire-f64.a
	$(CC) $(OPT) $^ -lm -o $@

# Host-only tools run over the double core: they produce data and tables.
$(BUILD)/tire-datagen: $(call objs,f64,tools/tire-datagen.c tools/cli.c tools/rng.c tools/sidewall.c) $(BUILD)/libtire-f64.a
	$(CC) $(OPT) $^ -lm -o $@

$(BUILD)/test-core-f32: $(call objs,f32,$(TEST_SRC) tools/rig.c) $(BUILD)/libtire-f32.a
	$(CC) $(OPT) $^ -lm -o $@
$(BUILD)/test-core-f64: $(call objs,f64,$(TEST_SRC) tools/rig.c) $(BUILD)/libtire-f64.a
	$(CC) $(OPT) $^ -lm -o $@

# The README's test command.
test: all
	BUILD=$(BUILD) ARM_CC=$(ARM_CC) bash tests/run.sh

# Core as firmware: Cortex-M4F, freestanding, linked with -nostdlib (README "Porting").
cross-core:
	BUILD=$(BUILD) ARM_CC=$(ARM_CC) bash tests/check_freestanding.sh

# Generated tables in gen/ (committed; gen-check proves they reproduce).
gen: $(BUILD)/f64/tire-sim
	$(BUILD)/f64/tire-sim reference --out gen/tire_reference.h

gen-check: $(BUILD)/f64/tire-sim
	@mkdir -p $(BUILD)/gen-check
	$(BUILD)/f64/tire-sim reference --out $(BUILD)/gen-check/tire_reference.h
	diff -u gen/tire_reference.h $(BUILD)/gen-check/tire_reference.h
	@echo "gen-check: gen/ reproduces"


figures: $(BUILD)/tire-sim
	BUILD=$(BUILD) GNUPLOT=$(GNUPLOT) bash tools/figures.sh

clean:
	rm -rf $(BUILD)

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)

# The README's main job: needs no CAN hardware.
.PHONY: demo
demo: $(BUILD)/tire-sim
	BUILD=$(BUILD) bash tools/demo.sh

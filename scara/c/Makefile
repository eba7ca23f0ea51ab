# The SCARA C library: every scara/c/*.c into build/libscara.so.
#   make          build/libscara.so (the generated model, the control laws, the simulation)
#   make rt       build/rt_loop, the 1 kHz real-time example (examples/rt_loop.c, POSIX clock_nanosleep)
#   make clean    remove build/
# C99 with the system compiler; no FMA contraction and no fast-math, so that the results equal the
# numba kernels' (compiled without fastmath) to round-off.

CC      ?= cc
CFLAGS  := -std=c99 -O2 -fPIC -Wall -Wextra -Werror -pedantic -ffp-contract=off
LDFLAGS := -shared
LDLIBS  := -lm

BUILD   := build
SOURCES := $(wildcard *.c)
HEADERS := $(wildcard *.h)
OBJECTS := $(patsubst %.c,$(BUILD)/%.o,$(SOURCES))
LIB     := $(BUILD)/libscara.so

.PHONY: all rt clean
.DEFAULT_GOAL := all

all: $(LIB)

$(BUILD):
	mkdir -p $@

# Every object depends on every header: the library is small, a header change rebuilds it all.
$(BUILD)/%.o: %.c $(HEADERS) Makefile | $(BUILD)
	$(CC) $(CFLAGS) -c $< -o $@

$(LIB): $(OBJECTS)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# The example is a program, not part of the library: linked with the library's objects, no shared library to find.
RT := $(BUILD)/rt_loop

rt: $(RT)

$(RT): examples/rt_loop.c $(OBJECTS) $(HEADERS) Makefile | $(BUILD)
	$(CC) $(CFLAGS) -o $@ $< $(OBJECTS) $(LDLIBS)

clean:
	rm -rf $(BUILD)

# gdr - Generalized Delaunay Refinement.  `make help` lists the targets.
#
# Settings -----------------------------------------------------------------
CC       ?= cc
PYTHON   ?= python3
# The Python that makes the venv (build/venv) when PYTHON is not given.
HOST_PYTHON ?= python3
# Unless PYTHON is given (`make check PYTHON=/path/python`), the Python tests
# run in a venv at build/venv holding tests/requirements.txt, made once.
ifeq ($(origin PYTHON),file)
PYTHON    = build/venv/bin/python
VENV      = build/venv/.stamp
endif
PREFIX   ?= /usr/local
DESTDIR  ?=
# -ffp-contract=off: a fused multiply-add breaks the error-free transformations
# the exact predicates rely on.  Never -ffast-math, for the same reason.
OPT      ?= -O2
CFLAGS   ?= $(OPT)
# Warnings are errors only where asked for (.ci/run sets WERROR=-Werror), so
# that a packager's newer compiler with new warnings still builds gdr.
WERROR   ?=
WARN      = -Wall -Wextra -Wshadow -Wmissing-prototypes $(WERROR)
STD       = -std=c11 -D_POSIX_C_SOURCE=200809L
# -fvisibility=hidden: the library's internals are not exported from any
# shared object it is linked into; include/gdr.h marks the public API.
ALLFLAGS  = $(STD) $(WARN) -ffp-contract=off -fno-fast-math -fvisibility=hidden -Iinclude -Isrc $(CFLAGS) $(SANFLAGS)
LDLIBS    = -lm
# dlopen (plug-ins, OSMesa, libpng) is in glibc's libc since 2.34; older
# C libraries need -ldl.
LDLIBS   += $(shell printf '\043include <dlfcn.h>\nint main(void) { return dlopen("", 0) != 0; }\n' | \
              $(CC) -x c - -o /dev/null >/dev/null 2>&1 || echo -ldl)
# Images (--png) need the OSMesa and libpng headers, found by pkg-config;
# `make PNG=0` builds without (then --png says what to install).  Both are
# dlopened by src/render.c only when an image is drawn (OSMesa pulls in
# libLLVM: ~50 MB a process; libpng and libz cost every run their start-up),
# so neither is linked; never link -lGL either (libGL renders black images).
PNG      ?= $(shell pkg-config --exists osmesa libpng 2>/dev/null && echo 1 || echo 0)
ifeq ($(PNG),1)
ALLFLAGS += -DGDR_HAVE_PNG $(shell pkg-config --cflags osmesa libpng)
endif

# `make SANITIZE=1 check` builds everything with AddressSanitizer and
# UndefinedBehaviorSanitizer into its own build folder.
ifeq ($(SANITIZE),1)
SANFLAGS  = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g
BUILD    ?= build/san
else
BUILD    ?= build/$(notdir $(CC))
endif

GDR      ?= ./gdr
LIB      ?= ./libgdr.a
ifeq ($(SANITIZE),1)
GDR       = $(BUILD)/gdr
LIB       = $(BUILD)/libgdr.a
endif

# The configuration: compiler, flags and libraries as detected or given.  A
# stamp per build folder (and one for ./gdr and ./libgdr.a, which every
# configuration shares) is rewritten only when it changes, and everything
# built depends on it: installing libpng-dev, PNG=0/1, SANITIZE=1 or other
# CFLAGS rebuild what they affect.
CONFIG       = $(CC) $(ALLFLAGS) $(LDLIBS)
CONFIG_STAMP = $(BUILD)/config.stamp
TOP_STAMP    = build/top.stamp
config_stamp = $(shell mkdir -p $(dir $(1)) && \
    if [ "$$(cat $(1) 2>/dev/null)" != '$(CONFIG)' ]; then echo '$(CONFIG)' > $(1); fi)
# Goals that build nothing leave the stamps alone: `make include-check`
# without the WERROR the last build had must not force a full rebuild.
NOBUILD_GOALS = include-check help clean man-lint
ifeq ($(MAKECMDGOALS),)
STAMP_GOALS  = all
else
STAMP_GOALS  = $(filter-out $(NOBUILD_GOALS),$(MAKECMDGOALS))
endif
ifneq ($(STAMP_GOALS),)
$(call config_stamp,$(CONFIG_STAMP))
ifeq ($(GDR),./gdr)
$(call config_stamp,$(TOP_STAMP))
endif
endif
ifeq ($(GDR),./gdr)
TOP_DEP      = $(TOP_STAMP)
endif

# Sources ------------------------------------------------------------------
LIB_SRC   = $(filter-out src/main.c,$(wildcard src/*.c))
LIB_OBJ   = $(LIB_SRC:src/%.c=$(BUILD)/%.o)
HEADERS   = $(wildcard include/*.h src/*.h)
UNIT_SRC  = $(wildcard tests/unit/test_*.c)
UNIT_BIN  = $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
# Unit tests link GMP (exact rational arithmetic, test-only) and pthreads.
TEST_LIBS = -lgmp -pthread

# Rules --------------------------------------------------------------------
.PHONY: all clean check include-check unit cli pytests demo bench install uninstall help man-lint images fuzz

all: $(GDR) $(LIB)

$(BUILD)/%.o: src/%.c $(HEADERS) $(CONFIG_STAMP) | $(BUILD)
	$(CC) $(ALLFLAGS) -c $< -o $@

$(BUILD):
	mkdir -p $(BUILD)/tests

# A stamp removed after the parse wrote it (`make clean all`): write it again.
$(CONFIG_STAMP) $(TOP_STAMP):
	@mkdir -p $(@D) && echo '$(CONFIG)' > $@

$(LIB): $(LIB_OBJ) $(TOP_DEP)
	rm -f $@
	ar rcs $@ $(LIB_OBJ)

# Plug-ins (-M@file.so) call the gdr_view_* functions of gdr: those, and
# only those, are exported (src/plugin.list), not every symbol (-rdynamic).
$(GDR): $(BUILD)/main.o $(LIB) src/plugin.list $(TOP_DEP)
	$(CC) $(ALLFLAGS) -Wl,--dynamic-list=src/plugin.list $(BUILD)/main.o $(LIB) $(LDLIBS) -o $@

# Placement plug-ins: the example examples/myplace.c and the test-only
# tests/plugins/*.c, for tests/test_strategy.py (GDR_PLUGINS).
PLUGINS   = $(BUILD)/plugins/myplace.so $(patsubst tests/plugins/%.c,$(BUILD)/plugins/%.so,$(wildcard tests/plugins/*.c))
$(BUILD)/plugins/myplace.so: examples/myplace.c include/gdr.h
	@mkdir -p $(@D)
	$(CC) $(ALLFLAGS) -shared -fPIC $< -o $@
$(BUILD)/plugins/%.so: tests/plugins/%.c include/gdr.h
	@mkdir -p $(@D)
	$(CC) $(ALLFLAGS) -shared -fPIC $< -o $@

# The failure-injection build (tests/builds.py): GDR_FAIL_ALLOC=n makes its
# n-th allocation fail, GDR_FAIL_WRITE=n its n-th output write; src/alloc.c.
$(BUILD)/fail/%.o: src/%.c $(HEADERS) $(CONFIG_STAMP)
	@mkdir -p $(@D)
	$(CC) $(ALLFLAGS) -DGDR_ALLOC_FAILURES -c $< -o $@

$(BUILD)/gdr-failalloc: $(BUILD)/fail/main.o $(LIB_OBJ:$(BUILD)/%=$(BUILD)/fail/%)
	rm -f $(BUILD)/fail/libgdr.a
	ar rcs $(BUILD)/fail/libgdr.a $(LIB_OBJ:$(BUILD)/%=$(BUILD)/fail/%)
	$(CC) $(ALLFLAGS) -Wl,--dynamic-list=src/plugin.list $(BUILD)/fail/main.o $(BUILD)/fail/libgdr.a $(LDLIBS) -o $@

$(BUILD)/tests/%: tests/unit/%.c $(LIB) $(HEADERS) tests/unit/check.h tests/unit/io_helpers.h | $(BUILD)
	@mkdir -p $(@D)
	$(CC) $(ALLFLAGS) $< $(LIB) $(TEST_LIBS) $(LDLIBS) -o $@

# `make check` runs every test: C unit tests, CLI cases kept as data, and the
# Python tests that validate every mesh with the independent checker.
check: include-check unit pytests

# The library's stack stays one-way: which module may include which header.
include-check:
	$(HOST_PYTHON) tools/check_includes.py

# test_io's locale test needs a locale with a decimal comma: built into the
# build folder (localedef needs no root; glibc finds it through LOCPATH).
$(BUILD)/locale/de_DE.UTF-8/LC_NUMERIC: | $(BUILD)
	@mkdir -p $(BUILD)/locale
	-@localedef -c -i de_DE -f UTF-8 $(BUILD)/locale/de_DE.UTF-8 2>/dev/null

# The C unit tests need no Python.  test_poly_io compares with Triangle's
# sample files only when GDR_TRIANGLE_DATA names them; tests/test_poly_samples.py
# runs it so with the test venv's `triangle` package.
unit: $(UNIT_BIN) $(BUILD)/locale/de_DE.UTF-8/LC_NUMERIC
	@set -e; for t in $(UNIT_BIN); do echo "== $$t"; \
	LOCPATH=$(BUILD)/locale $$t; done

cli: $(GDR) $(VENV)
	GDR=$(GDR) $(PYTHON) -m pytest -q tests/test_cli_cases.py

pytests: $(GDR) $(VENV) $(PLUGINS) $(BUILD)/tests/test_poly_io
	GDR=$(GDR) GDR_PLUGINS=$(BUILD)/plugins GDR_UNIT=$(BUILD)/tests $(PYTHON) -m pytest -q tests

demo: $(GDR) $(VENV)
	$(GDR) -V examples/spiral.node
	$(PYTHON) tools/meshcheck examples/spiral.1.node examples/spiral.1.ele

# `make bench BENCH_ARGS="--quick"` (or --sizes, --refine-sizes, --reps 5 ...)
# to change the runs; tools/bench.py --help lists them.
bench: $(BUILD)/bench_driver $(GDR) $(VENV)
	$(PYTHON) tools/bench.py --driver $(BUILD)/bench_driver --gdr $(GDR) $(BENCH_ARGS)

$(BUILD)/bench_driver: tools/bench_driver.c $(LIB) $(HEADERS) | $(BUILD)
	$(CC) $(ALLFLAGS) $< $(LIB) $(LDLIBS) -o $@

build/venv/.stamp: tests/requirements.txt
	$(HOST_PYTHON) -m venv build/venv
	build/venv/bin/pip install -q -r tests/requirements.txt
	touch $@

# The README's pictures (examples/images/), made again from the examples.
images: $(GDR) $(VENV)
	$(PYTHON) tools/make_images.py --gdr $(GDR)

man-lint:
	mandoc -Tlint -Wwarning man/gdr.1

# libFuzzer targets (clang, libclang-rt-14-dev): `make fuzz FUZZ_SECONDS=60`
# runs each for that long (0: replay the seed corpus only); tests/fuzz/run.sh.
fuzz:
	FUZZ_SECONDS='$(FUZZ_SECONDS)' tests/fuzz/run.sh

install: $(GDR) $(LIB)
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib \
	    $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(GDR) $(DESTDIR)$(PREFIX)/bin/gdr
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/libgdr.a
	install -m 644 include/gdr.h $(DESTDIR)$(PREFIX)/include/gdr.h
	install -m 644 man/gdr.1 $(DESTDIR)$(PREFIX)/share/man/man1/gdr.1
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig
	printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: gdr\nDescription: Generalized Delaunay Refinement: 2D quality meshes\nVersion: %s\nLibs: -L$${libdir} -lgdr $(LDLIBS)\nCflags: -I$${includedir}\n' \
	    '$(PREFIX)' "$$(sed -n 's/^#define GDR_VERSION \"\(.*\)\"/\1/p' include/gdr.h)" \
	    > $(DESTDIR)$(PREFIX)/lib/pkgconfig/gdr.pc

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/gdr $(DESTDIR)$(PREFIX)/lib/libgdr.a \
	    $(DESTDIR)$(PREFIX)/lib/pkgconfig/gdr.pc \
	    $(DESTDIR)$(PREFIX)/include/gdr.h $(DESTDIR)$(PREFIX)/share/man/man1/gdr.1

clean:
	rm -rf build gdr libgdr.a

help:
	@echo "make            build ./gdr and ./libgdr.a (CC=clang for clang)"
	@echo "make check      build and run every test (SANITIZE=1: under ASan+UBSan)"
	@echo "make unit       C unit tests only"
	@echo "make include-check  which module may include which header (part of check)"
	@echo "make cli        command-line cases in tests/cli only"
	@echo "make pytests    Python tests (meshes validated by tools/meshcheck)"
	@echo "make demo       mesh an example and check it"
	@echo "make bench      compare speed and memory with Triangle"
	@echo "make man-lint   lint the manual page"
	@echo "make fuzz       libFuzzer targets, FUZZ_SECONDS each (default 60)"
	@echo "make images     draw the README's pictures into examples/images/"
	@echo "make install    install binary, library, header, manual (PREFIX, DESTDIR)"
	@echo "make clean      remove build products"

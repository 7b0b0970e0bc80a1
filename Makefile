# gdr - Generalized Delaunay Refinement.  `make help` lists the targets.
#
# Settings -----------------------------------------------------------------
CC       ?= cc
PYTHON   ?= python3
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
WARN      = -Wall -Wextra -Werror
STD       = -std=c11 -D_POSIX_C_SOURCE=200809L
ALLFLAGS  = $(STD) $(WARN) -ffp-contract=off -fno-fast-math -Iinclude -Isrc $(CFLAGS) $(SANFLAGS)
LDLIBS    = -lm
# Images (--png) need the OSMesa headers and libpng, found by pkg-config;
# `make PNG=0` builds without (then --png says what to install; use another
# BUILD folder when switching).  OSMesa is dlopened by src/render.c only
# when an image is drawn (it pulls in libLLVM: ~50 MB a process), so it is
# never linked; never link -lGL either (libGL renders black images).
PNG      ?= $(shell pkg-config --exists osmesa libpng 2>/dev/null && echo 1 || echo 0)
ifeq ($(PNG),1)
ALLFLAGS += -DGDR_HAVE_PNG $(shell pkg-config --cflags osmesa libpng)
LDLIBS   += $(shell pkg-config --libs libpng)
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

# Sources ------------------------------------------------------------------
LIB_SRC   = $(filter-out src/main.c,$(wildcard src/*.c))
LIB_OBJ   = $(LIB_SRC:src/%.c=$(BUILD)/%.o)
HEADERS   = $(wildcard include/*.h src/*.h)
UNIT_SRC  = $(wildcard tests/unit/test_*.c)
UNIT_BIN  = $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
# Unit tests link GMP (exact rational arithmetic, test-only) and pthreads.
TEST_LIBS = -lgmp -pthread

# Rules --------------------------------------------------------------------
.PHONY: all clean check unit cli pytests demo bench install uninstall help man-lint images fuzz

all: $(GDR) $(LIB)

$(BUILD)/%.o: src/%.c $(HEADERS) | $(BUILD)
	$(CC) $(ALLFLAGS) -c $< -o $@

$(BUILD):
	mkdir -p $(BUILD)/tests

$(LIB): $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $(LIB_OBJ)

# -rdynamic: plug-ins (-M@file.so) call the gdr_view_* functions of gdr.
$(GDR): $(BUILD)/main.o $(LIB)
	$(CC) $(ALLFLAGS) -rdynamic $(BUILD)/main.o $(LIB) $(LDLIBS) -o $@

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
$(BUILD)/fail/%.o: src/%.c $(HEADERS)
	@mkdir -p $(@D)
	$(CC) $(ALLFLAGS) -DGDR_ALLOC_FAILURES -c $< -o $@

$(BUILD)/gdr-failalloc: $(BUILD)/fail/main.o $(LIB_OBJ:$(BUILD)/%=$(BUILD)/fail/%)
	rm -f $(BUILD)/fail/libgdr.a
	ar rcs $(BUILD)/fail/libgdr.a $(LIB_OBJ:$(BUILD)/%=$(BUILD)/fail/%)
	$(CC) $(ALLFLAGS) $(BUILD)/fail/main.o $(BUILD)/fail/libgdr.a $(LDLIBS) -o $@

$(BUILD)/tests/%: tests/unit/%.c $(LIB) $(HEADERS) tests/unit/check.h tests/unit/io_helpers.h | $(BUILD)
	$(CC) $(ALLFLAGS) $< $(LIB) $(TEST_LIBS) $(LDLIBS) -o $@

# `make check` runs every test: C unit tests, CLI cases kept as data, and the
# Python tests that validate every mesh with the independent checker.
check: unit pytests

# test_io's locale test needs a locale with a decimal comma: built into the
# build folder (localedef needs no root; glibc finds it through LOCPATH).
$(BUILD)/locale/de_DE.UTF-8/LC_NUMERIC: | $(BUILD)
	@mkdir -p $(BUILD)/locale
	-@localedef -c -i de_DE -f UTF-8 $(BUILD)/locale/de_DE.UTF-8 2>/dev/null

# test_poly_io compares with Triangle's sample files: those of the test venv's
# `triangle` package when there is one (GDR_TRIANGLE_DATA overrides).
unit: $(UNIT_BIN) $(BUILD)/locale/de_DE.UTF-8/LC_NUMERIC $(VENV)
	@set -e; data=$${GDR_TRIANGLE_DATA:-$$($(PYTHON) -c 'import os, triangle; \
	print(os.path.join(os.path.dirname(triangle.__file__), "data"))' 2>/dev/null)}; \
	for t in $(UNIT_BIN); do echo "== $$t"; \
	GDR_TRIANGLE_DATA=$$data LOCPATH=$(BUILD)/locale $$t; done

cli: $(GDR) $(VENV)
	GDR=$(GDR) $(PYTHON) -m pytest -q tests/test_cli_cases.py

pytests: $(GDR) $(VENV) $(PLUGINS)
	GDR=$(GDR) GDR_PLUGINS=$(BUILD)/plugins $(PYTHON) -m pytest -q tests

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
	python3 -m venv build/venv
	build/venv/bin/pip install -q -r tests/requirements.txt
	touch $@

# The README's pictures (examples/images/), made again from the examples.
images: $(GDR)
	python3 tools/make_images.py --gdr $(GDR)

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
	printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: gdr\nDescription: Generalized Delaunay Refinement: 2D quality meshes\nVersion: %s\nLibs: -L$${libdir} -lgdr $(LDLIBS) -Wl,--export-dynamic\nCflags: -I$${includedir}\n' \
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
	@echo "make cli        command-line cases in tests/cli only"
	@echo "make pytests    Python tests (meshes validated by tools/meshcheck)"
	@echo "make demo       mesh an example and check it"
	@echo "make bench      compare speed and memory with Triangle"
	@echo "make man-lint   lint the manual page"
	@echo "make fuzz       libFuzzer targets, FUZZ_SECONDS each (default 60)"
	@echo "make images     draw the README's pictures into examples/images/"
	@echo "make install    install binary, library, header, manual (PREFIX, DESTDIR)"
	@echo "make clean      remove build products"

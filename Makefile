# matfit — build, test, demo, bench, install.
#   make          build/matfit and build/libmatfit.a
#   make demo     installs what is missing (as root), builds, runs the main job
#   make check    the whole test suite (unit, CLI, bad input, sanitizers)
#   make bench    benchmarks (bench/README.md)
#   make fuzz     builds the libFuzzer targets (run by hand: see tests/fuzz/)

CC      ?= cc
PREFIX  ?= /usr/local
DESTDIR ?=
BUILD   ?= build
OPT     ?= -O2 -g
SANFLAGS ?=
PKGS    := gsl nlopt jansson
DEB_PKGS := libgsl-dev libnlopt-dev libcsv-dev libjansson-dev libcmocka-dev \
            gnuplot-nox pkg-config

PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka 2>/dev/null)

CFLAGS_ALL = -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wpedantic \
             -Werror=implicit-function-declaration -Iinclude $(PKG_CFLAGS) \
             $(OPT) $(SANFLAGS) $(CFLAGS)
LDLIBS_ALL = $(PKG_LIBS) -lcsv -lm $(SANFLAGS) $(LDFLAGS)

LIB_SRC := $(wildcard fit/*.c model/*.c diagnose/*.c reports/*.c)
CLI_SRC := $(wildcard cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c)
HDRS := $(wildcard include/matfit/*.h cli/*.h)

LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
TESTS   := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

.PHONY: all deps demo check check-unit check-cli check-asan bench fuzz \
        install clean datasets

all: $(BUILD)/matfit $(BUILD)/libmatfit.a

$(BUILD)/obj/%.o: %.c $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -c $< -o $@

$(BUILD)/libmatfit.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

$(BUILD)/matfit: $(CLI_OBJ) $(BUILD)/libmatfit.a
	$(CC) $(CLI_OBJ) $(BUILD)/libmatfit.a -o $@ $(LDLIBS_ALL)

$(BUILD)/tests/%: tests/%.c tests/harness.h $(BUILD)/libmatfit.a
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(CMOCKA_CFLAGS) $< $(BUILD)/libmatfit.a -o $@ \
	    $(CMOCKA_LIBS) $(LDLIBS_ALL)

# Installs the missing Debian packages when run as root; otherwise prints
# the one command that would.
deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' \
	    || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "make deps: installing$$missing" >&2; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
	      apt-get install -y -qq --no-install-recommends $$missing >&2; \
	  else \
	    echo "make deps: missing packages; run: sudo apt-get install -y$$missing" >&2; \
	    exit 1; \
	  fi; \
	fi

demo: deps
	$(MAKE) all
	sh datasets/demo.sh $(BUILD)/matfit

check: deps
	$(MAKE) all
	$(MAKE) check-unit check-cli
	$(MAKE) check-asan
	@echo "make check: all suites passed"

check-unit: $(TESTS)
	@sh tests/run_unit.sh $(TESTS)

check-cli: $(BUILD)/matfit
	@sh tests/cli.sh $(BUILD)/matfit

# The unit and CLI suites again, built with AddressSanitizer and UBSan.
check-asan:
	$(MAKE) BUILD=build/asan OPT="-O1 -g -fno-omit-frame-pointer" \
	    SANFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all" \
	    build/asan/matfit $(TEST_SRC:tests/%.c=build/asan/tests/%)
	@ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
	    MATFIT_SANITIZED=1 sh tests/run_unit.sh \
	    $(TEST_SRC:tests/%.c=build/asan/tests/%)
	@ASAN_OPTIONS=detect_leaks=1 sh tests/cli.sh build/asan/matfit

bench: deps all
	sh bench/run.sh $(BUILD)/matfit

FUZZ_TARGETS := $(patsubst tests/fuzz/%.c,build/fuzz/%,$(wildcard tests/fuzz/fuzz_*.c))
fuzz: $(FUZZ_TARGETS)
build/fuzz/%: tests/fuzz/%.c $(LIB_SRC) $(HDRS)
	@mkdir -p $(dir $@)
	clang -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -Iinclude $(PKG_CFLAGS) \
	    -fsanitize=fuzzer,address,undefined $< $(LIB_SRC) -o $@ \
	    $(PKG_LIBS) -lcsv -lm

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(BUILD)/matfit $(DESTDIR)$(PREFIX)/bin/matfit
	install -m 644 docs/matfit.1 $(DESTDIR)$(PREFIX)/share/man/man1/matfit.1

clean:
	rm -rf build

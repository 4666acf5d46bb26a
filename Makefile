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
PKGS    := gsl nlopt jansson sqlite3
# libpq: its header only; the library dlopens it for a postgresql:// archive
PQ_CFLAGS = $(shell pkg-config --cflags libpq 2>/dev/null)
DEB_PKGS := libgsl-dev libnlopt-dev libcsv-dev libjansson-dev libcmocka-dev \
            libsqlite3-dev sqlite3 libpq-dev postgresql \
            gnuplot-nox pkg-config calculix-ccx clang libclang-rt-14-dev \
            python3 python3-numpy python3-pytest python3-pip python3-setuptools g++ locales \
            chromium
# The test suite's interpreter: Debian's (its numpy and pytest come from
# make deps), whatever python3 comes first on PATH.  `make python` installs
# for the python3 the user has (first on PATH: a pyenv or venv one too);
# the package needs no numpy (python/matfit/_arr.py).
PYTHON  ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)
PYTHON_USER ?= python3

PKG_CFLAGS = $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka 2>/dev/null)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka 2>/dev/null)

# The library's version and the shared library's soname (major version).
VERSION := $(shell sed -n 's/^\#define MF_VERSION "\(.*\)"/\1/p' include/matfit/version.h)
SOMAJOR := $(firstword $(subst ., ,$(VERSION)))

CFLAGS_ALL = -std=c11 -D_POSIX_C_SOURCE=200809L -Wall -Wextra -Wpedantic -fPIC \
             -Werror=implicit-function-declaration -Iinclude -Iread $(PKG_CFLAGS) $(PQ_CFLAGS) \
             $(OPT) $(SANFLAGS) $(CFLAGS)
LDLIBS_ALL = $(PKG_LIBS) -lcsv -lm -ldl -pthread $(SANFLAGS) $(LDFLAGS)

LIB_SRC := $(wildcard core/*.c read/*.c physics/*.c fit/*.c params/*.c model/*.c diagnose/*.c archive/*.c \
                      reports/*.c pipeline/*.c)
CLI_SRC := $(wildcard cli/*.c)
TEST_SRC := $(wildcard tests/test_*.c)
HDRS := $(wildcard include/matfit/*.h cli/*.h read/*.h archive/*.h)

LIB_OBJ := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
TESTS   := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)

.PHONY: all deps demo check check-full check-unit check-cli check-archive check-fullfs check-cxx check-rooms check-asan check-fuzz check-oom bench fuzz check-examples \
        install clean datasets check-browser python check-python check-coverage

all: $(BUILD)/matfit $(BUILD)/libmatfit.a $(BUILD)/libmatfit.so.$(VERSION) $(BUILD)/matfit.pc

# The library's sources see core/clocale.h first: their printf and strtod
# family run in the C locale whatever the host program set (the CLI's and
# the tests' sources do not need it).
LIB_CFLAGS = $(if $(filter $(LIB_SRC),$<),-include core/clocale.h)
$(BUILD)/obj/%.o: %.c $(HDRS) core/clocale.h Makefile
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) $(LIB_CFLAGS) -c $< -o $@

$(BUILD)/libmatfit.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@ && ar rcs $@ $^

# The public API: every header but the library's internal ones (installed,
# and the only names the shared library exports).
INTERNAL_HDRS := $(addprefix include/matfit/,guard.h slurp.h sha256.h memtext.h stats.h bigalloc.h)
PUBLIC_HDRS := $(filter-out $(INTERNAL_HDRS),$(wildcard include/matfit/*.h))

# The shared library exports what the public headers declare and nothing
# else (a version script made from them: every mf_ name they mention).
$(BUILD)/libmatfit.map: $(PUBLIC_HDRS) Makefile
	@mkdir -p $(dir $@)
	@{ echo '{ global:'; grep -ohE '\bmf_[a-z0-9_]+\b' $(PUBLIC_HDRS) | sort -u | sed 's/$$/;/'; \
	   echo 'local: *; };'; } > $@

# The shared library, versioned: libmatfit.so.X.Y.Z with soname libmatfit.so.X.
$(BUILD)/libmatfit.so.$(VERSION): $(LIB_OBJ) $(BUILD)/libmatfit.map
	$(CC) -shared -Wl,-soname,libmatfit.so.$(SOMAJOR) -Wl,--version-script=$(BUILD)/libmatfit.map \
	    $(LIB_OBJ) -o $@ $(LDLIBS_ALL)
	ln -sf libmatfit.so.$(VERSION) $(BUILD)/libmatfit.so.$(SOMAJOR)
	ln -sf libmatfit.so.$(SOMAJOR) $(BUILD)/libmatfit.so

# pkg-config's description of the installed library (PREFIX as installed).
$(BUILD)/matfit.pc: Makefile include/matfit/version.h
	@mkdir -p $(dir $@)
	printf '%s\n' 'prefix=$(PREFIX)' 'includedir=$${prefix}/include' 'libdir=$${prefix}/lib' '' \
	    'Name: matfit' 'Description: material-test recordings to fitted material parameters' \
	    'Version: $(VERSION)' 'Requires: gsl jansson' 'Requires.private: nlopt sqlite3' \
	    'Cflags: -I$${includedir}' 'Libs: -L$${libdir} -lmatfit' \
	    'Libs.private: -lcsv -lm -ldl -pthread' > $@

# The command links GSL, jansson and libcsv statically where their archives
# are installed (Debian's -dev packages ship them; NLopt's ships none):
# the dynamic loader's mapping and relocation of libgsl is ~1.5 ms of every
# run, a fortieth of a whole batch.  Sanitizer builds link as the library does.
CLI_STATIC := $(and $(wildcard /usr/lib/*/libgsl.a),$(wildcard /usr/lib/*/libgslcblas.a),\
                    $(wildcard /usr/lib/*/libjansson.a),$(wildcard /usr/lib/*/libcsv.a),\
                    $(wildcard /usr/lib/*/libsqlite3.a))
CLI_LDLIBS = $(if $(CLI_STATIC),$(if $(SANFLAGS),$(LDLIBS_ALL),\
                 -Wl,-Bstatic -lgsl -lgslcblas -ljansson -lcsv -lsqlite3 -Wl,-Bdynamic -lnlopt -ldl -lm \
                 -pthread $(LDFLAGS)),$(LDLIBS_ALL))

$(BUILD)/matfit: $(CLI_OBJ) $(BUILD)/libmatfit.a
	$(CC) $(CLI_OBJ) $(BUILD)/libmatfit.a -o $@ $(CLI_LDLIBS)

# The synthetic-data generators (datasets/gen/): test support, not library.
SYNTH_SRC := $(wildcard datasets/gen/synth*.c)
SYNTH_OBJ := $(SYNTH_SRC:%.c=$(BUILD)/obj/%.o)
$(BUILD)/obj/datasets/gen/%.o: datasets/gen/%.c datasets/gen/synth.h $(HDRS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Idatasets/gen -c $< -o $@

$(BUILD)/tests/%: tests/%.c tests/harness.h $(BUILD)/libmatfit.a $(SYNTH_OBJ)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Idatasets/gen $(CMOCKA_CFLAGS) $< $(SYNTH_OBJ) \
	    $(BUILD)/libmatfit.a -o $@ $(CMOCKA_LIBS) $(LDLIBS_ALL)

# The reference batch: regenerated by `make datasets`; a test checks that
# the committed files are exactly the generator's output.
$(BUILD)/gen_reference: datasets/gen/generate.c $(SYNTH_OBJ) $(BUILD)/libmatfit.a
	$(CC) $(CFLAGS_ALL) -Idatasets/gen $< $(SYNTH_OBJ) $(BUILD)/libmatfit.a \
	    -o $@ $(LDLIBS_ALL)

datasets: $(BUILD)/gen_reference
	$(BUILD)/gen_reference datasets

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

# Built on both cores and quietly (the compiler's lines go to
# $(BUILD)/demo-build.log, shown only when the build fails): the result first.
demo: deps
	@mkdir -p $(BUILD)
	@echo "make demo: building (both cores; the log in $(BUILD)/demo-build.log)"
	@$(MAKE) -j2 all > $(BUILD)/demo-build.log 2>&1 || { tail -40 $(BUILD)/demo-build.log; exit 1; }
	@sh datasets/demo.sh $(BUILD)/matfit

# The statistical suites at full size (make check runs them sized for CI's
# budget): the coverage over 400 replicate batches, each fuzz target for
# ten minutes, the allocation-failure harness at every allocation.
check-full: all $(BUILD)/gen_reference $(BUILD)/matfit-shared $(BUILD)/failmalloc.so $(TESTS)
	@MATFIT_FULL=1 $(BUILD)/tests/test_archive > /dev/null && echo "archive: the full randomised series passed"
	@MATFIT_FULL=1 $(BUILD)/tests/test_design > /dev/null && echo "design: ten random designs recovered"
	@sh tests/coverage.sh $(BUILD)/matfit $(BUILD)/gen_reference 400
	@sh tests/coverage.sh $(BUILD)/matfit $(BUILD)/gen_reference 400 other
	$(MAKE) check-fuzz FUZZ_SMOKE_S=600
	@OOM_ALL=1 sh tests/oom.sh $(BUILD)/matfit-shared $(BUILD)/failmalloc.so

# The builds run on both cores; the suites one after another.
check:
	$(MAKE) -j2 all $(TESTS) $(BUILD)/gen_reference
	$(MAKE) check-unit check-cli check-archive check-fullfs check-cxx check-rooms check-examples \
	    check-python check-coverage check-browser
	$(MAKE) check-asan
	$(MAKE) check-fuzz
	$(MAKE) check-oom
	@echo "make check: all suites passed"

# The installed library as a C user has it: `make install` into a scratch
# prefix, examples/batch_params.c built with pkg-config alone, run on the
# reference batch; its parameter file equals the CLI's but for the times.
check-examples: all
	@sh tests/examples.sh $(BUILD)

# The Python package (python/): staged in build/python with the shared
# library inside it, installed for $(PYTHON_USER) (the python3 on PATH)
# offline by python/install.py, which needs no pip, wheel or numpy.
python: all
	@sh python/stage.sh $(BUILD) $(VERSION)
	@$(PYTHON_USER) python/install.py $(BUILD)/python
	@cd / && $(PYTHON_USER) -c 'import matfit; print("make python: matfit", matfit.__version__, \
	    "installed for", __import__("sys").executable)'

# pytest against the CLI on the reference batch and ../shared/real/, then
# the staged package installed into a scratch folder and used from there
# (its own copy of the library, nothing from the checkout).
check-python: all
	@MATFIT_LIBRARY=$(BUILD)/libmatfit.so.$(SOMAJOR) MATFIT_CLI=$(BUILD)/matfit \
	    PYTHONPATH=python PYTHONDONTWRITEBYTECODE=1 $(PYTHON) -m pytest -q -p no:cacheprovider \
	    python/tests
	@sh python/plain.sh $(BUILD) $(PYTHON) $(PYTHON_USER) $(BUILD)/libmatfit.so.$(SOMAJOR)
	@sh python/stage.sh $(BUILD) $(VERSION)
	@sh python/check_install.sh $(PYTHON) $(BUILD)

# The predictions' intervals against the scatter of 100 replicate batches
# drawn from each of two truths, the reference's and another material's
# (docs/ACTUATOR.md, "Uncertainty").
check-coverage: $(BUILD)/matfit $(BUILD)/gen_reference
	@sh tests/coverage.sh $(BUILD)/matfit $(BUILD)/gen_reference 100
	@sh tests/coverage.sh $(BUILD)/matfit $(BUILD)/gen_reference 100 other

check-unit: $(TESTS)
	@sh tests/run_unit.sh $(TESTS)

check-cli: $(BUILD)/matfit $(BUILD)/gen_reference
	@sh tests/cli.sh $(BUILD)/matfit

# The lot archive through the command line on SQLite (many writers at
# once, kill -9 during add, a version-1 archive migrated) and on a
# PostgreSQL server the script starts (make deps installs postgresql; said
# plainly when it is absent).
check-archive: $(BUILD)/matfit
	@sh tests/archive.sh $(BUILD)/matfit $(PYTHON)

# Every public header from C++ (g++ -Wall -Werror), linked and run.
check-cxx: $(BUILD)/libmatfit.a
	@mkdir -p $(BUILD)/tests
	@for h in include/matfit/*.h; do echo "#include \"matfit/$${h##*/}\""; done \
	    > $(BUILD)/tests/all_headers.h
	g++ -std=c++17 -Wall -Wextra -Werror -Iinclude -I$(BUILD)/tests $(PKG_CFLAGS) \
	    tests/cxx/headers.cpp $(BUILD)/libmatfit.a -o $(BUILD)/tests/cxx_headers $(LDLIBS_ALL)
	@$(BUILD)/tests/cxx_headers

# The house's one-way rule: no source includes a later room's header; and
# the shared library exports its public API only, every name of it
# declared in an installed header; and every long static function with its
# Inputs/Returns block.
check-rooms: $(BUILD)/libmatfit.so.$(VERSION)
	@sh tests/rooms.sh
	@sh tests/style.sh
	@sh tests/abi.sh $(BUILD)/libmatfit.so.$(VERSION) $(PUBLIC_HDRS)

# A disk that fills up and a file-size limit, for real: a small tmpfs in a
# private mount namespace (tests/fullfs.sh).
check-fullfs: $(BUILD)/matfit
	@sh tests/fullfs.sh $(BUILD)/matfit

# The unit and CLI suites again, built with AddressSanitizer and UBSan; a
# sanitizer report exits 99 (not matfit's 1 for bad input) and the CLI
# suite fails on any report in a command's stderr (MATFIT_SANITIZED).
check-asan:
	$(MAKE) -j2 BUILD=build/asan OPT="-O1 -g -fno-omit-frame-pointer" \
	    SANFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=all" \
	    build/asan/matfit $(TEST_SRC:tests/%.c=build/asan/tests/%)
	@ASAN_OPTIONS=detect_leaks=1:exitcode=99 UBSAN_OPTIONS=print_stacktrace=1:exitcode=99 \
	    MATFIT_SANITIZED=1 sh tests/run_unit.sh \
	    $(TEST_SRC:tests/%.c=build/asan/tests/%)
	@ASAN_OPTIONS=detect_leaks=1:exitcode=99 UBSAN_OPTIONS=print_stacktrace=1:exitcode=99 \
	    MATFIT_SANITIZED=1 sh tests/cli.sh build/asan/matfit

# The benchmarks: their own Python stack from Debian (installed as root).
BENCH_PKGS := python3-lmfit python3-scipy valgrind
bench: deps all $(BUILD)/bench/bench $(BUILD)/gen_reference
	@missing=""; for p in $(BENCH_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' \
	    || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ] && [ "$$(id -u)" = 0 ]; then \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
	    apt-get install -y -qq --no-install-recommends $$missing >&2; fi
	sh bench/run.sh $(BUILD)/matfit

$(BUILD)/bench/bench: bench/bench.c $(SYNTH_OBJ) $(BUILD)/libmatfit.a
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_ALL) -Idatasets/gen $< $(SYNTH_OBJ) $(BUILD)/libmatfit.a -o $@ $(LDLIBS_ALL)

FUZZ_TARGETS := $(patsubst tests/fuzz/%.c,build/fuzz/%,$(wildcard tests/fuzz/fuzz_*.c))
fuzz: $(FUZZ_TARGETS)

# The allocation-failure harness: every allocation of each command in
# tests/oom.sh made to fail in turn (a preloaded shim); no crash, a message.
$(BUILD)/failmalloc.so: tests/oom/failmalloc.c
	@mkdir -p $(dir $@)
	$(CC) -shared -fPIC -O1 -o $@ $< -ldl
# The command as the library links (GSL and jansson shared): the shim tells
# the libraries' own allocation bugs by the library a caller lies in.
$(BUILD)/matfit-shared: $(CLI_OBJ) $(BUILD)/libmatfit.a
	$(CC) $(CLI_OBJ) $(BUILD)/libmatfit.a -o $@ $(LDLIBS_ALL)
check-oom: $(BUILD)/matfit-shared $(BUILD)/failmalloc.so
	@sh tests/oom.sh $(BUILD)/matfit-shared $(BUILD)/failmalloc.so

# A short smoke run of every fuzz target (the long runs are `make fuzz`
# and by hand): each on a scratch copy of its seed corpus, 6 s (sized for
# make check's 8 minutes; make check-full runs each for 600 s), any crash,
# leak, overrun or hang fails the check.
FUZZ_SMOKE_S ?= 5
check-fuzz:
	$(MAKE) -j2 $(FUZZ_TARGETS)
	@sh tests/fuzz/smoke.sh $(FUZZ_SMOKE_S) $(FUZZ_TARGETS)
# The library once for every target: instrumented for libFuzzer, ASan and
# UBSan (fuzzer-no-link), each target then linked against it.
FUZZ_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -g -O1 -Werror=implicit-function-declaration \
              -Iinclude -Iread $(PKG_CFLAGS) $(PQ_CFLAGS) -fno-sanitize-recover=all
FUZZ_OBJ := $(LIB_SRC:%.c=build/fuzz/obj/%.o)
build/fuzz/obj/%.o: %.c $(HDRS) core/clocale.h Makefile
	@mkdir -p $(dir $@)
	clang $(FUZZ_CFLAGS) -include core/clocale.h -fsanitize=fuzzer-no-link,address,undefined \
	    -c $< -o $@
build/fuzz/libmatfit.a: $(FUZZ_OBJ)
	rm -f $@ && ar rcs $@ $^
build/fuzz/%: tests/fuzz/%.c build/fuzz/libmatfit.a
	@mkdir -p $(dir $@)
	clang $(FUZZ_CFLAGS) -fsanitize=fuzzer,address,undefined $< build/fuzz/libmatfit.a -o $@ \
	    $(PKG_LIBS) -lcsv -lm -ldl -pthread

# The reference batch's report in headless Chromium, with a screenshot
# (build/report.png); installs Debian's chromium when run as root.
# The report page in headless Chromium (make deps installs it): it renders,
# nothing overflows, every figure has its elements (tests/browser.sh).
check-browser: all
	@sh tests/browser.sh $(BUILD)/matfit

install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 \
	    $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/matfit
	install -m 644 $(PUBLIC_HDRS) $(DESTDIR)$(PREFIX)/include/matfit/
	install -m 644 $(BUILD)/libmatfit.a $(DESTDIR)$(PREFIX)/lib/libmatfit.a
	install -m 755 $(BUILD)/libmatfit.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/
	ln -sf libmatfit.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libmatfit.so.$(SOMAJOR)
	ln -sf libmatfit.so.$(SOMAJOR) $(DESTDIR)$(PREFIX)/lib/libmatfit.so
	sed 's|^prefix=.*|prefix=$(PREFIX)|' $(BUILD)/matfit.pc > $(DESTDIR)$(PREFIX)/lib/pkgconfig/matfit.pc
	install -m 755 $(BUILD)/matfit $(DESTDIR)$(PREFIX)/bin/matfit
	install -m 644 docs/matfit.1 $(DESTDIR)$(PREFIX)/share/man/man1/matfit.1
	install -d $(DESTDIR)$(PREFIX)/share/matfit
	install -m 644 docs/tolerances.json $(DESTDIR)$(PREFIX)/share/matfit/tolerances.json
	install -d $(DESTDIR)$(PREFIX)/share/bash-completion/completions \
	    $(DESTDIR)$(PREFIX)/share/zsh/site-functions
	install -m 644 cli/completion/matfit.bash \
	    $(DESTDIR)$(PREFIX)/share/bash-completion/completions/matfit
	install -m 644 cli/completion/_matfit $(DESTDIR)$(PREFIX)/share/zsh/site-functions/_matfit

clean:
	rm -rf build

# shearjam build. `make` builds every tool into bin/; `make test` installs what is
# missing, builds, and runs every test (the command CI runs).
CXX      ?= g++
CXXFLAGS ?= -O2 -g
WARN     := -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter
ifdef WERROR
WARN     += -Werror
endif
# HDF5 (with its high-level library, which pkg-config's hdf5.pc leaves out) and Eigen, found
# by pkg-config, else by h5cc -show, else at Debian's paths. Give HDF5_CFLAGS, HDF5_LIBS or
# EIGEN_CFLAGS on the command line to use others (a conda or spack prefix, a cluster module).
PKG_CONFIG ?= pkg-config
comma := ,
ifeq ($(origin HDF5_CFLAGS)$(origin HDF5_LIBS),undefinedundefined)
  ifeq ($(shell $(PKG_CONFIG) --exists hdf5 2>/dev/null && echo yes),yes)
    HDF5_CFLAGS := $(shell $(PKG_CONFIG) --cflags hdf5)
    HDF5_LIBDIR := $(shell $(PKG_CONFIG) --libs-only-L hdf5)
  else ifneq ($(shell command -v h5cc 2>/dev/null),)
    HDF5_CFLAGS := $(filter -I%,$(shell h5cc -show))
    HDF5_LIBDIR := $(filter -L%,$(shell h5cc -show))
  else
    HDF5_CFLAGS := -I/usr/include/hdf5/serial
    HDF5_LIBDIR := -L/usr/lib/x86_64-linux-gnu/hdf5/serial
  endif
  # -rpath: tools built against a non-system HDF5 still find it when run.
  HDF5_LIBS := $(HDF5_LIBDIR) $(patsubst -L%,-Wl$(comma)-rpath$(comma)%,$(filter-out -L/usr/lib%,$(HDF5_LIBDIR))) -lhdf5_hl -lhdf5
endif
EIGEN_CFLAGS ?= $(or $(shell $(PKG_CONFIG) --cflags eigen3 2>/dev/null),-I/usr/include/eigen3)
JSON_CFLAGS ?= $(shell $(PKG_CONFIG) --cflags nlohmann_json 2>/dev/null)
CPPFLAGS += -Ilib -Ibuild
# Third-party headers as system headers: our warning flags are not theirs.
CPPFLAGS += $(patsubst -I%,-isystem %,$(EIGEN_CFLAGS) $(HDF5_CFLAGS) $(JSON_CFLAGS))
LDLIBS   := $(HDF5_LIBS) -pthread
# COIN-OR CLP, the LP solver behind force-balance: its headers only for lib/force_balance.cpp
# (the one source that includes them), its libraries only on the link lines of the programs
# that call it (bin/force-balance, bin/unit-tests).
CLP_CFLAGS ?= $(or $(shell $(PKG_CONFIG) --cflags clp 2>/dev/null),-I/usr/include/coin)
CLP_LIBS   ?= $(or $(shell $(PKG_CONFIG) --libs clp 2>/dev/null),-lClp -lCoinUtils)
# CHOLMOD (SuiteSparse), the sparse Cholesky factorisation of force-balance's witness search:
# the same rule, its headers only for lib/sparse_cholesky.cpp.
# (Debian 12's SuiteSparse 5 has no .pc file; SuiteSparse 7, e.g. conda-forge's, has CHOLMOD.pc.)
CHOLMOD_CFLAGS ?= $(or $(shell $(PKG_CONFIG) --cflags CHOLMOD 2>/dev/null),-I/usr/include/suitesparse)
CHOLMOD_LIBS   ?= $(or $(shell $(PKG_CONFIG) --libs CHOLMOD 2>/dev/null),-lcholmod)
# Tools and benchmarks are built without assertions; the unit tests and the library objects
# they link are a separate object set (build/check/) with assertions on (Eigen's included).
RELEASE  := -DNDEBUG
# -fno-math-errno: sqrt inlines and vectorises (nothing here reads errno); -fopenmp-simd: the
# `#pragma omp simd` loops (no OpenMP runtime); -ffp-contract=off: no a * b + c fused into one
# rounding anywhere, so a build for a processor with FMA (-march=native, CXXFLAGS=-march=...)
# gives the bits of the default one (GCC contracts by default where the target has FMA; the
# vector clones have it off in any case, lib/simd.hpp).
STD      := -std=c++17 -fno-math-errno -fopenmp-simd -ffp-contract=off

TOOLS    := $(notdir $(basename $(wildcard tools/*.cpp)))
LIB_SRC  := $(wildcard lib/*.cpp)
LIB_OBJ  := $(LIB_SRC:lib/%.cpp=build/lib/%.o)
UNIT_SRC := $(wildcard tests/unit/*.cpp)
UNIT_OBJ := $(UNIT_SRC:tests/unit/%.cpp=build/check/unit/%.o)
CHECK_LIB_OBJ := $(LIB_SRC:lib/%.cpp=build/check/lib/%.o)
# Microbenchmarks (bench/NAME.cpp -> bin/bench-NAME), built by `make bench` only.
BENCH    := $(patsubst bench/%.cpp,bin/bench-%,$(wildcard bench/*.cpp))

.PHONY: all test unit bats deps clean format validate bench demo study install uninstall variant
all: $(TOOLS:%=bin/%)

# The git revision goes into one generated header, rewritten only when it changes,
# so a commit does not rebuild the world.
GITREV := $(shell git rev-parse --short=12 HEAD 2>/dev/null || echo unknown)$(shell git diff --quiet HEAD 2>/dev/null || echo -dirty)
build/gitrev.h: FORCE
	@mkdir -p build
	@echo '#define SHEARJAM_GIT "$(GITREV)"' > $@.new
	@cmp -s $@.new $@ && rm $@.new || mv $@.new $@
FORCE:

build/lib/version.o build/check/lib/version.o: build/gitrev.h

build/lib/force_balance.o build/check/lib/force_balance.o: CPPFLAGS += $(patsubst -I%,-isystem %,$(CLP_CFLAGS))
bin/force-balance: LDLIBS += $(CLP_LIBS) $(CHOLMOD_LIBS)
build/lib/sparse_cholesky.o build/check/lib/sparse_cholesky.o: CPPFLAGS += $(patsubst -I%,-isystem %,$(CHOLMOD_CFLAGS))

build/lib/%.o: lib/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(STD) $(CXXFLAGS) $(WARN) $(CPPFLAGS) $(RELEASE) -MMD -MP -c $< -o $@

build/tools/%.o: tools/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(STD) $(CXXFLAGS) $(WARN) $(CPPFLAGS) $(RELEASE) -MMD -MP -c $< -o $@

build/libshearjam.a: $(LIB_OBJ)
	ar rcs $@ $^

# The tool and benchmark objects are built by pattern rules only, so make would treat them as
# intermediate and delete them after linking; the next run (with the .d files now naming
# them) would then recompile every tool (`make study` after `make test`). Keep them.
.SECONDARY: $(TOOLS:%=build/tools/%.o) $(BENCH:bin/bench-%=build/bench/%.o)

bin/%: build/tools/%.o build/libshearjam.a
	@mkdir -p bin
	$(CXX) $(CXXFLAGS) $< build/libshearjam.a $(LDLIBS) -o $@

# Determinism across clones and compilers (tests/determinism.bats): the files with vector lanes
# rebuilt alone as one variant, NAME, with VARIANT_CXX (default: $(CXX)) and VARIANT_FLAGS (e.g.
# -DSJ_NO_CLONES -march=x86-64-v3: the AVX2 clone only), linked with the rest of the library
# into build/variant/NAME/{aqs-shear,dem-friction,ls-compress}.
SIMD_SRC := lib/dem.cpp lib/event_md.cpp lib/harmonic.cpp lib/minimize.cpp lib/pair_list.cpp
VARIANT_TOOLS := aqs-shear dem-friction ls-compress
VARIANT_CXX ?= $(CXX)
# (No prerequisites, so that variants build in parallel: `make all` first.)
variant:
	@test -n "$(NAME)" || { echo "make variant NAME=... [VARIANT_CXX=...] [VARIANT_FLAGS=...]"; exit 2; }
	@test -f build/libshearjam.a || { echo "make all first"; exit 2; }
	@mkdir -p build/variant/$(NAME)
	@for f in $(SIMD_SRC); do \
	  $(VARIANT_CXX) $(STD) $(CXXFLAGS) $(CPPFLAGS) $(RELEASE) $(VARIANT_FLAGS) -c $$f -o build/variant/$(NAME)/$$(basename $$f .cpp).o || exit 1; done
	@for t in $(VARIANT_TOOLS); do \
	  $(CXX) $(CXXFLAGS) build/tools/$$t.o build/variant/$(NAME)/*.o build/libshearjam.a $(LDLIBS) -o build/variant/$(NAME)/$$t || exit 1; done

build/bench/%.o: bench/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(STD) $(CXXFLAGS) $(WARN) $(CPPFLAGS) $(RELEASE) -MMD -MP -c $< -o $@

bin/bench-%: build/bench/%.o build/libshearjam.a
	@mkdir -p bin
	$(CXX) $(CXXFLAGS) $< build/libshearjam.a $(LDLIBS) -o $@

build/check/lib/%.o: lib/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(STD) $(CXXFLAGS) $(WARN) $(CPPFLAGS) -MMD -MP -c $< -o $@

build/check/unit/%.o: tests/unit/%.cpp
	@mkdir -p $(dir $@)
	$(CXX) $(STD) $(CXXFLAGS) $(WARN) $(CPPFLAGS) -MMD -MP -c $< -o $@

build/check/libshearjam.a: $(CHECK_LIB_OBJ)
	ar rcs $@ $^

bin/unit-tests: $(UNIT_OBJ) build/check/libshearjam.a
	@mkdir -p bin
	$(CXX) $(CXXFLAGS) $(UNIT_OBJ) build/check/libshearjam.a $(LDLIBS) $(CLP_LIBS) $(CHOLMOD_LIBS) -lgtest -lgtest_main -pthread -o $@

deps:
	@bash scripts/install-deps.sh

# The README's test command. Installs what is missing, builds, runs unit and tool tests.
test: deps
	@$(MAKE) --no-print-directory -j2 WERROR=1 all bin/unit-tests
	@bash scripts/run-tests.sh

unit: bin/unit-tests
	bin/unit-tests

# Long physics runs and benchmarks: not part of `make test`.
validate: all
	bash bench/validate.sh
bench: all $(BENCH)
	bash bench/run-all.sh

demo: deps
	@$(MAKE) --no-print-directory -j2 all
	@bash scripts/demo.sh

format:
	clang-format -i lib/*.hpp lib/*.cpp tools/*.cpp tests/unit/*.cpp

clean:
	rm -rf build bin

# make install PREFIX=DIR: the tools to DIR/bin, the Python reader sjio.py to a directory on
# Debian's Python path for /usr/local (elsewhere: add PYDIR to PYTHONPATH). DESTDIR for packagers.
PREFIX ?= /usr/local
BINDIR ?= $(PREFIX)/bin
PYDIR  ?= $(PREFIX)/lib/python3/dist-packages
install: all
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(PYDIR)
	install -m 755 $(TOOLS:%=bin/%) $(DESTDIR)$(BINDIR)
	install -m 644 scripts/sjio.py $(DESTDIR)$(PYDIR)
uninstall:
	rm -f $(TOOLS:%=$(DESTDIR)$(BINDIR)/%) $(DESTDIR)$(PYDIR)/sjio.py

-include $(LIB_OBJ:.o=.d) $(CHECK_LIB_OBJ:.o=.d) $(UNIT_OBJ:.o=.d) $(TOOLS:%=build/tools/%.d) $(BENCH:bin/bench-%=build/bench/%.d)

# The study (Snakemake); default config: small, one machine.
study: deps
	@$(MAKE) --no-print-directory -j2 all
	/usr/bin/snakemake -c2 --rerun-incomplete

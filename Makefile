# shearjam build. `make` builds every tool into bin/; `make test` installs what is
# missing, builds, and runs every test (the command CI runs).
CXX      ?= g++
CXXFLAGS ?= -O2 -g
WARN     := -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter
ifdef WERROR
WARN     += -Werror
endif
CPPFLAGS += -Ilib -Ibuild -isystem /usr/include/eigen3 -isystem /usr/include/hdf5/serial
# Tools and benchmarks are built without assertions; the unit tests and the library objects
# they link are a separate object set (build/check/) with assertions on (Eigen's included).
RELEASE  := -DNDEBUG
LDLIBS   := -L/usr/lib/x86_64-linux-gnu/hdf5/serial -lhdf5_hl -lhdf5 -pthread
STD      := -std=c++17

TOOLS    := $(notdir $(basename $(wildcard tools/*.cpp)))
LIB_SRC  := $(wildcard lib/*.cpp)
LIB_OBJ  := $(LIB_SRC:lib/%.cpp=build/lib/%.o)
UNIT_SRC := $(wildcard tests/unit/*.cpp)
UNIT_OBJ := $(UNIT_SRC:tests/unit/%.cpp=build/check/unit/%.o)
CHECK_LIB_OBJ := $(LIB_SRC:lib/%.cpp=build/check/lib/%.o)
# Microbenchmarks (bench/NAME.cpp -> bin/bench-NAME), built by `make bench` only.
BENCH    := $(patsubst bench/%.cpp,bin/bench-%,$(wildcard bench/*.cpp))

.PHONY: all test unit bats deps clean format validate bench demo study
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
	$(CXX) $(CXXFLAGS) $(UNIT_OBJ) build/check/libshearjam.a $(LDLIBS) -lgtest -lgtest_main -pthread -o $@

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

-include $(LIB_OBJ:.o=.d) $(CHECK_LIB_OBJ:.o=.d) $(UNIT_OBJ:.o=.d) $(TOOLS:%=build/tools/%.d)

# The study (Snakemake); default config: small, one machine.
study: deps
	@$(MAKE) --no-print-directory -j2 all
	/usr/bin/snakemake -c2 --rerun-incomplete

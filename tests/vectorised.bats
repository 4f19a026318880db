#!/usr/bin/env bats
# Issue 31.2: the DEM contact law is split into named parts (lib/dem_contact_law.hpp) that GCC
# must still vectorise after inlining them: a part that takes a three-double struct, or a flag
# read from a returned struct, leaves the loop scalar without a warning (one or seven of nine
# variants vectorised, dem-friction 1.4x slower). This compiles lib/dem.cpp as the Makefile does
# and counts the law's vectorised loops per clone width.
bats_require_minimum_version 1.5.0
setup() { load helpers; }

@test "the DEM contact law's block loop is vectorised in the 8 variants it was before the split, for AVX2 and AVX-512" {
  [[ $(g++ -dumpversion) == 12* ]] || skip "the counts are GCC 12's (found $(g++ -dumpversion))"
  cd "$REPO"
  run -0 bash -c "g++ -std=c++17 -fno-math-errno -fopenmp-simd -ffp-contract=off -O2 -Ilib -Ibuild \
    -isystem /usr/include/eigen3 -isystem /usr/include/hdf5/serial -DNDEBUG -c lib/dem.cpp \
    -o '$BATS_TEST_TMPDIR/dem.o' -fopt-info-vec-optimized 2>&1 | grep 'dem_contact_law.hpp.*loop vectorized'"
  local wide32 wide64
  wide32=$(grep -c "using 32 byte vectors" <<< "$output")
  wide64=$(grep -c "using 64 byte vectors" <<< "$output")
  echo "AVX2: $wide32, AVX-512: $wide64 vectorised variants"
  [[ $wide32 -ge 8 && $wide64 -ge 8 ]]
}

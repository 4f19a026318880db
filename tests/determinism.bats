#!/usr/bin/env bats
# Issue 31.4: the same bits whichever vector clone runs and whichever compiler built it. The
# files with vector lanes (lib/simd.hpp's SJ_VECTOR_CLONES) are rebuilt as variants (make
# variant): the SSE2 baseline alone, the AVX2 target alone, the AVX-512 target alone (each
# when this processor has it), and Clang's build (one version: Clang 14 clones no templates);
# aqs-shear (CG and FIRE), dem-friction and ls-compress linked with each must write the
# numbers bin/ writes, bit for bit. A control variant that lets GCC fuse a * b + c
# (-ffp-contract=fast on an FMA target) must differ: the comparison sees a last-bit change.
bats_require_minimum_version 1.5.0

setup_file() {
  load helpers
  export V="$REPO/build/variant"
  has() { grep -qw "$1" /proc/cpuinfo; }
  make -s -C "$REPO" all >/dev/null
  local jobs=()
  build() { make -s -C "$REPO" variant NAME="$1" VARIANT_CXX="$2" VARIANT_FLAGS="$3" > "$BATS_FILE_TMPDIR/$1.log" 2>&1; }
  build base g++ "-DSJ_NO_CLONES" & jobs+=($!)
  if has avx2 && has fma; then build v3 g++ "-DSJ_NO_CLONES -march=x86-64-v3" & jobs+=($!); fi
  wait "${jobs[@]}"
  jobs=()
  if has avx512f; then build v4 g++ "-DSJ_NO_CLONES -march=x86-64-v4" & jobs+=($!); fi
  if has avx2 && has fma; then build fma g++ "-DSJ_NO_CLONES -march=x86-64-v3 -ffp-contract=fast" & jobs+=($!); fi
  wait "${jobs[@]}"
  if command -v clang++ >/dev/null; then build clang clang++ ""; fi
  # fixed inputs: a jammed random packing (AQS, DEM) and a hard-sphere fluid (LS)
  export W="$BATS_FILE_TMPDIR/w"
  mkdir -p "$W"
  $PY "$REPO/scripts/random_centres.py" 300 0.66 5 "$W/rc.xyz"
  gen-hs -n 300 --phi 0.45 --seed 4 --equil-sweeps 50 --sweeps 0 --reproducible -o "$W/fluid.h5md" 2>/dev/null
  aqs-shear --strain 0 "$W/rc.xyz" -o "$W/jammed.h5md" 2>/dev/null
}
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }
# This processor has the instruction set extension $1 (a variant for a target it lacks cannot run).
has() { grep -qw "$1" /proc/cpuinfo; }

# Every run of one binary directory ($1) into directory $2.
runs() {
  local bin=$1 out=$2
  mkdir -p "$out"
  "$bin/aqs-shear" --strain 0.01 --dgamma 1e-3 --snapshot-every 0.005 "$W/rc.xyz" -o "$out/cg.h5md" 2>/dev/null
  "$bin/aqs-shear" --strain 0.004 --dgamma 1e-3 --min fire "$W/rc.xyz" -o "$out/fire.h5md" 2>/dev/null
  "$bin/dem-friction" --mu 1 --zeta-n 3 --time 2 --record-every 0.1 "$W/jammed.h5md" -o "$out/dem.h5md" 2>/dev/null
  "$bin/dem-friction" --mu 0 --time 2 --record-every 0.1 "$W/jammed.h5md" -o "$out/dem0.h5md" 2>/dev/null
  "$bin/ls-compress" --rate 0.05 --seed 2 "$W/fluid.h5md" -o "$out/ls.h5md" 2>/dev/null
}

# The files of two directories whose datasets (the provenance aside: it names the binary's
# build) differ in any bit.
differing() {
  $PY - "$1" "$2" <<'PY'
import os, sys, h5py, numpy as np
a, b = sys.argv[1:3]
out = []
for name in sorted(os.listdir(a)):
    data = []
    for d in (a, b):
        with h5py.File(os.path.join(d, name), "r") as f:
            got = {}
            f.visititems(lambda k, o: got.__setitem__(k, o[()]) if isinstance(o, h5py.Dataset) and k != "parameters/provenance" else None)
            data.append(got)
    x, y = data
    if x.keys() != y.keys() or any(np.asarray(x[k]).tobytes() != np.asarray(y[k]).tobytes() for k in x):
        out.append(name)
print(" ".join(out) if out else "none")
PY
}

@test "the reference runs (bin/: the clone this processor picks) are deterministic and non-trivial" {
  runs "$REPO/bin" ref
  runs "$REPO/bin" again
  run -0 differing ref again
  assert_output none
  run -0 h5 ref/dem.h5md "print(f['series/sliding_fraction/value'].shape[0] > 10, abs(f['series/kinetic_energy/value'][-1]) > 0)"
  assert_output "True True"
}

# The variant $1 (built in setup_file) writes bin/'s numbers, bit for bit.
same_bits_as_bin() {
  [[ -x $V/$1/aqs-shear ]] || { cat "$BATS_FILE_TMPDIR/$1.log"; false; }
  runs "$REPO/bin" ref && runs "$V/$1" got
  run -0 differing ref got
  assert_output none
}

@test "the SSE2 baseline alone gives the same bits" {
  same_bits_as_bin base
}

@test "the AVX2 (x86-64-v3) target alone gives the same bits" {
  has avx2 && has fma || skip "this processor has no AVX2/FMA"
  same_bits_as_bin v3
}

@test "the AVX-512 (x86-64-v4) target alone gives the same bits" {
  has avx512f || skip "this processor has no AVX-512"
  same_bits_as_bin v4
}

@test "Clang's build of the vector code gives the same bits" {
  command -v clang++ >/dev/null || skip "clang++ is not installed"
  same_bits_as_bin clang
}

@test "control: fused multiply-adds outside the clones (-ffp-contract=fast on AVX2) change the DEM's last bits" {
  has avx2 && has fma || skip "this processor has no AVX2/FMA"
  [[ -x $V/fma/dem-friction ]] || { cat "$BATS_FILE_TMPDIR/fma.log"; false; }
  runs "$REPO/bin" ref && runs "$V/fma" got
  run -0 differing ref got
  [[ $output == *dem.h5md* ]] || { echo "the control did not differ: $output"; false; }
}

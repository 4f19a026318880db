#!/usr/bin/env bats
# Issue 12: a bounded fuzz test of the readers through a tool. Byte flips and truncations of a
# valid H5MD and a valid extended XYZ file (chosen by a fixed seed) are either read or refused
# with one line naming the file and exit 65; never a crash, a hang, or an internal error (exit
# 70); and an H5MD file that is read gives the very answer of the valid one (every array and
# all metadata are checksummed). 24 runs, a few seconds. The bulk of the fuzzing (900 cases,
# the same rules, the data compared field by field) runs in one process in the unit tests:
# tests/unit/test_reader_fuzz.cpp.

bats_require_minimum_version 1.5.0
setup_file() {
  load helpers
  export FIX="$BATS_FILE_TMPDIR/fix"
  make_fixtures "$FIX"
  mkdir -p "$BATS_FILE_TMPDIR/cases"
  $PY - "$FIX" "$BATS_FILE_TMPDIR/cases" <<'PYEOF'
import random, sys
fix, out = sys.argv[1:]
rng = random.Random(12)
for name, flips, cuts in [("fluid.h5", 12, 4), ("fluid.xyz", 4, 4)]:
    data = open("%s/%s" % (fix, name), "rb").read()
    ext = name.split(".")[1]
    for k in range(flips):
        b = bytearray(data)
        pos = rng.randrange(len(b))
        b[pos] ^= 1 << rng.randrange(8)
        open("%s/flip%03d_%d.%s" % (out, k, pos, ext), "wb").write(bytes(b))
    for k in range(cuts):
        n = rng.randrange(1, len(data))
        open("%s/cut%03d_%d.%s" % (out, k, n, ext), "wb").write(data[:n])
PYEOF
  fabric --tol 0.05 --format json "$FIX/fluid.h5" -o "$BATS_FILE_TMPDIR/valid.json" 2>/dev/null
}
setup() { load helpers; }

@test "fuzz: flipped and truncated H5MD and extended XYZ files are read or refused with exit 65, never a crash; a read H5MD file gives the valid file's answer" {
  local n=0 refused=0 same=0
  for f in "$BATS_FILE_TMPDIR"/cases/*; do
    run --separate-stderr timeout 10 fabric --tol 0.05 --format json "$f" -o "$BATS_TEST_TMPDIR/out.json"
    case $status in
      0) if [[ $f == *.h5 ]]; then
           run -0 $PY -c "import json, sys; a, b = (json.load(open(p))['mean'] for p in sys.argv[1:]); print(a == b)" \
             "$BATS_FILE_TMPDIR/valid.json" "$BATS_TEST_TMPDIR/out.json"
           [[ $output == True ]] || { echo "$(basename "$f"): read, but fabric's answer changed"; return 1; }
           same=$((same + 1))
         fi ;;
      65) assert_one_line_error fabric "$f"; refused=$((refused + 1)) ;;
      *) echo "$(basename "$f"): exit $status: $stderr"; return 1 ;;
    esac
    n=$((n + 1))
  done
  echo "$n cases, $refused refused, $same H5MD read with the same answer"
  (( n == 24 && refused >= 8 ))
}

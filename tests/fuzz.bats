#!/usr/bin/env bats
# Issue 12: a bounded fuzz test of the readers. Byte flips and truncations of a valid H5MD
# and a valid extended XYZ file are either read (a flip in padding or in a value) or refused
# with one line naming the file and exit 65; never a crash, a hang, or an internal error
# (exit 70). 160 runs: ~20 s of CPU, ~1 min on a loaded 2-core machine. (Flips that change values silently are issue 12.5:
# checksums in the H5MD writer and reader.)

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
for name, flips, cuts in [("fluid.h5", 80, 20), ("fluid.xyz", 40, 20)]:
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
}
setup() { load helpers; }

@test "fuzz: flipped and truncated H5MD and extended XYZ files are read or refused with exit 65, never a crash" {
  local n=0 refused=0
  for f in "$BATS_FILE_TMPDIR"/cases/*; do
    run --separate-stderr timeout 10 fabric --tol 0.05 "$f"
    case $status in
      0) ;;
      65) assert_one_line_error fabric "$f"; refused=$((refused + 1)) ;;
      *) echo "$(basename "$f"): exit $status: $stderr"; return 1 ;;
    esac
    n=$((n + 1))
  done
  echo "$n cases, $refused refused"
  (( n == 160 && refused > 25 ))
}

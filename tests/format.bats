#!/usr/bin/env bats
# Issue 31.7: the C++ sources are formatted by .clang-format (Google style, 120 columns), and
# stay so: `make format` rewrites them, this test fails on any file it would change.
bats_require_minimum_version 1.5.0
setup() { load helpers; }

sources() { ls "$REPO"/lib/*.hpp "$REPO"/lib/*.cpp "$REPO"/tools/*.cpp "$REPO"/tests/unit/*.cpp; }

@test "every C++ file is as clang-format --style=file leaves it (make format fixes it), no line over 120 columns" {
  command -v clang-format >/dev/null || skip "clang-format is not installed (apt-get install clang-format)"
  local bad=()
  for f in $(sources); do
    clang-format --style=file:"$REPO/.clang-format" "$f" | cmp -s - "$f" || bad+=("${f#"$REPO"/}")
  done
  [[ ${#bad[@]} -eq 0 ]] || { echo "not formatted (run make format): ${bad[*]}"; false; }
  run awk 'length > 120 {print FILENAME ":" FNR}' $(sources)
  assert_output ""
}

@test "the check finds a badly formatted file and a long line" {
  command -v clang-format >/dev/null || skip "clang-format is not installed"
  printf 'int  main( ) {return 0;}\n' > "$BATS_TEST_TMPDIR/bad.cpp"
  run -1 bash -c "clang-format --style=file:'$REPO/.clang-format' '$BATS_TEST_TMPDIR/bad.cpp' | cmp -s - '$BATS_TEST_TMPDIR/bad.cpp'"
  printf '// %0130d\n' 0 > "$BATS_TEST_TMPDIR/long.cpp"
  run awk 'length > 120 {print FILENAME ":" FNR}' "$BATS_TEST_TMPDIR/long.cpp"
  assert_output --partial "long.cpp:1"
}

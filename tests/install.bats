#!/usr/bin/env bats
# make install PREFIX=..., the Makefile's dependency lookup, install-deps.sh without root.
bats_require_minimum_version 1.5.0
setup() { load helpers; cd "$BATS_TEST_TMPDIR"; }

@test "make install PREFIX=DIR: every tool in DIR/bin runs from there, sjio.py importable" {
  run -0 make -C "$REPO" --no-print-directory install PREFIX="$BATS_TEST_TMPDIR/prefix"
  for tool in $(all_tools); do
    [[ -x prefix/bin/$tool ]] || { echo "missing prefix/bin/$tool"; false; }
  done
  run -0 env PATH=/usr/bin:/bin prefix/bin/sj-convert --version
  [[ $output == "sj-convert "* ]]
  run -0 env PYTHONPATH=prefix/lib/python3/dist-packages $PY -c "import sjio; print(sjio.__file__.endswith('prefix/lib/python3/dist-packages/sjio.py'))"
  assert_output True
  run -0 make -C "$REPO" --no-print-directory uninstall PREFIX="$BATS_TEST_TMPDIR/prefix"
  [[ -z $(ls prefix/bin) ]]
}

@test "the Makefile takes HDF5 and Eigen from pkg-config, h5cc, or the command line" {
  run -0 make -C "$REPO" --no-print-directory -n -B build/lib/h5md.o
  [[ $output == *"-isystem $(pkg-config --cflags-only-I hdf5 | sed 's/^-I//; s/ *$//')"* ]]
  # without pkg-config: h5cc -show
  run -0 make -C "$REPO" --no-print-directory -n -B PKG_CONFIG=false build/lib/h5md.o bin/sj-convert
  [[ $output == *"-isystem $(h5cc -show | grep -o -- '-I[^ ]*' | head -1 | sed 's/^-I//')"* ]]
  [[ $output == *"-lhdf5_hl -lhdf5"* ]]
  # given on the command line: used as they are
  run -0 make -C "$REPO" --no-print-directory -n -B HDF5_CFLAGS=-I/opt/hdf5/include HDF5_LIBS="-L/opt/hdf5/lib -lhdf5_hl -lhdf5" build/lib/h5md.o bin/sj-convert
  [[ $output == *"-isystem /opt/hdf5/include"* && $output == *"-L/opt/hdf5/lib -lhdf5_hl -lhdf5"* ]]
}

@test "install-deps.sh, not root and no sudo: says what to do, installs nothing, exit 1" {
  id nobody >/dev/null 2>&1 || skip "no user 'nobody' to run as"
  command -v setpriv >/dev/null || skip "no setpriv"
  # A copy that wants one package that is missing, run as nobody with no sudo on PATH.
  sed 's/^build_pkgs=(/build_pkgs=(shearjam-no-such-package /' "$REPO/scripts/install-deps.sh" > deps.sh
  chmod 755 deps.sh "$BATS_TEST_TMPDIR"
  run -1 --separate-stderr setpriv --reuid=nobody --regid=nogroup --clear-groups env PATH=/usr/bin:/bin HOME=/tmp bash deps.sh </dev/null
  [[ $stderr == *"missing Debian packages: shearjam-no-such-package"* ]]
  [[ $stderr == *"not root and no usable sudo"* && $stderr == *"make install PREFIX="* ]]
}

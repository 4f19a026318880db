#!/usr/bin/env bash
# Install the Debian packages shearjam needs, and only those that are missing.
# Idempotent: when everything is present it runs dpkg queries only (well under a second).
#   scripts/install-deps.sh            build + test dependencies
#   scripts/install-deps.sh --oracles  also the optional independent oracles (LAMMPS, Voro++)
set -euo pipefail

build_pkgs=(g++ make pkg-config libeigen3-dev libhdf5-dev nlohmann-json3-dev libgtest-dev coinor-libclp-dev libsuitesparse-dev)
test_pkgs=(bats bats-support bats-assert clang-format python3-numpy python3-h5py python3-ase python3-mdanalysis python3-cvxopt hdf5-tools bsdutils slurm-wlm munge)
study_pkgs=(snakemake python3-pandas python3-matplotlib python3-jsonschema python3-yaml)
oracle_pkgs=(lammps voro++-dev)

want=("${build_pkgs[@]}" "${test_pkgs[@]}" "${study_pkgs[@]}")
[[ "${1:-}" == "--oracles" ]] && want+=("${oracle_pkgs[@]}")

missing=()
command -v dpkg-query >/dev/null || { echo "install-deps: no dpkg (not Debian or Ubuntu): install a C++17 compiler, make, pkg-config, HDF5 (+hl), Eigen 3, nlohmann-json, GoogleTest, bats, and python3 h5py numpy ase (see the README, Installing without root)" >&2; exit 1; }
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ $(id -u) -eq 0 ]]; then
  SUDO=
elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
  SUDO=sudo
elif [[ -t 0 ]] && command -v sudo >/dev/null; then
  SUDO=sudo   # asks for a password on this terminal
else
  cat >&2 <<EOF
install-deps: missing Debian packages: ${missing[*]}
install-deps: not root and no usable sudo, so nothing was installed. Either
  - ask an administrator to run: apt-get install ${missing[*]}
  - or build without root: install a C++17 compiler, HDF5 (with its hl library), Eigen 3,
    nlohmann-json and GoogleTest in a prefix you own (conda: conda install -c conda-forge
    cxx-compiler make pkg-config hdf5 eigen nlohmann_json gtest bats-core h5py numpy ase
    snakemake pandas matplotlib; spack: spack install hdf5+hl eigen nlohmann-json googletest),
    put its bin on PATH and its lib/pkgconfig on PKG_CONFIG_PATH, then run 'make' (the Makefile
    finds HDF5 and Eigen by pkg-config or h5cc; or give HDF5_CFLAGS= HDF5_LIBS= EIGEN_CFLAGS=)
    and 'make install PREFIX=\$HOME/.local'.
  - on a cluster: 'module load' the HDF5 and Eigen modules, then 'make'.
EOF
  exit 1
fi
if ! command -v apt-get >/dev/null; then
  echo "install-deps: no apt-get (not Debian or Ubuntu): install the equivalents of ${missing[*]} with your package manager, or see the README (Installing without root)" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# Install the Debian packages shearjam needs, and only those that are missing.
# Idempotent: when everything is present it runs dpkg queries only (well under a second).
#   scripts/install-deps.sh            build + test dependencies
#   scripts/install-deps.sh --oracles  also the optional independent oracles (LAMMPS, Voro++)
set -euo pipefail

build_pkgs=(g++ make pkg-config libeigen3-dev libhdf5-dev nlohmann-json3-dev libgtest-dev)
test_pkgs=(bats bats-support bats-assert python3-numpy python3-h5py python3-ase hdf5-tools bsdutils)
study_pkgs=(snakemake python3-pandas python3-matplotlib python3-jsonschema python3-yaml)
oracle_pkgs=(lammps voro++-dev libcgal-dev)

want=("${build_pkgs[@]}" "${test_pkgs[@]}" "${study_pkgs[@]}")
[[ "${1:-}" == "--oracles" ]] && want+=("${oracle_pkgs[@]}")

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
if [[ $(id -u) -ne 0 ]]; then SUDO=sudo; else SUDO=; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# The main job until the Snakemake study lands: generate a hard-sphere fluid, transform
# it (decompress a copy, export to extended XYZ), and analyse it, all through pipes.
# Outputs go to results/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/bin:$PATH"
out=results/demo
mkdir -p "$out"

echo "1. equilibrated fluid at phi = 0.45 (N = 1000), then MC compression to 0.55"
gen-hs -n 1000 --phi 0.55 --sweeps 1000 --seed 1 -o "$out/fluid-0.55.h5md"

echo "2. decompress it to phi = 0.45 by rescaling, equilibrate, and export for OVITO/ASE (one pipe)"
gen-hs --from "$out/fluid-0.55.h5md" --phi 0.45 --sweeps 2000 --seed 2 \
  | tee "$out/fluid-0.45.h5md" | sj-convert - -o "$out/fluid-0.45.xyz"

echo "3. analyse"
if [[ -x bin/gofr ]]; then
  gofr "$out/fluid-0.45.h5md" -o "$out/gofr-0.45.csv" && echo "   g(r) -> $out/gofr-0.45.csv"
fi
if [[ -x bin/fabric ]]; then
  fabric "$out/fluid-0.55.h5md" --tol 0.01 -o "$out/fabric-0.55.json" && echo "   contacts, Q6 -> $out/fabric-0.55.json"
fi
sj-convert --info "$out/fluid-0.45.h5md" > "$out/fluid-0.45.info.json"
/usr/bin/python3 - "$out/fluid-0.45.h5md" <<'PY'
import h5py, json, sys
f = h5py.File(sys.argv[1])
prov = json.loads(f["parameters/provenance"][()])
p, e = f["series/reduced_pressure/value"][-1]
cs = (1 + .45 + .45**2 - .45**3) / (1 - .45) ** 3
print(f"   P/(rho kT) at phi = 0.45: {p:.3f} +- {e:.3f} (Carnahan-Starling {cs:.4f})")
print("   provenance chain:", " -> ".join(r["tool"] for r in prov))
PY
echo "done: $out"

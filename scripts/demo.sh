#!/usr/bin/env bash
# The main job on the embedded default input: installs, builds, generates a non-uniform
# sampling of an 8-pointed star with 40° tips (points shuffled), reconstructs its intrinsic shape and writes
# out/demo.svg (open it in a browser), out/demo.obj and out/demo.json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out
./build/ishape_gen_curve --shape star --points 120 --variation 3 --seed 7 -o out/demo.xy
./build/ishape reconstruct out/demo.xy -o out/demo.svg --show-bc0 --report out/demo.json
./build/ishape reconstruct out/demo.xy -o out/demo.obj --quiet
echo "demo: wrote out/demo.svg (drawing), out/demo.obj (polygon), out/demo.json (report)"

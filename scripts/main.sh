#!/usr/bin/env bash
# The main job: set up, build, compile the Phong sample (listings, slot counts, bytecode) and render it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
mkdir -p out
./build/bin/hlslc /T vs_1_1 /E VS samples/phong.fx /Fc out/phong.vs.asm /Fo out/phong.vs.bin
./build/bin/hlslc /T ps_2_0 /E PS samples/phong.fx /Fc out/phong.ps.asm /Fo out/phong.ps.bin
cat out/phong.vs.asm out/phong.ps.asm
./build/bin/hlslc render samples/phong.toml -o out/phong.png --stats
echo "listings and bytecode in out/ (phong.vs.asm, phong.ps.asm, *.bin); the rendered image is out/phong.png"

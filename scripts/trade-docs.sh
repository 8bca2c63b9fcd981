#!/bin/bash
# Regenerates the trade tables and plots of docs/accuracy.md ("Trade-offs"): the trade table and plot of every
# sample in samples/trade, and the sweeps. Timings are this machine's (only the ratios mean anything); errors
# and slots are deterministic. Usage: scripts/trade-docs.sh [build/bin/hlslc] > /tmp/trade-tables.txt
set -euo pipefail
cd "$(dirname "$0")/.."
HLSLC=${1:-build/bin/hlslc}
mkdir -p docs/img
for s in diffuse phong phong32 phong128; do
  echo "\$ hlslc trade samples/trade/$s.toml --plot docs/img/trade-$s.svg"
  "$HLSLC" trade "samples/trade/$s.toml" --repeats 7 --plot "docs/img/trade-$s.svg" 2>/dev/null
  echo
done
sweep() {  # name, variant, spec, steps
  echo "\$ hlslc trade samples/trade/phong.toml --variant $2 --sweep $3 --steps $4 --plot docs/img/trade-sweep-$1.svg"
  "$HLSLC" trade samples/trade/phong.toml --variant "$2" --sweep "$3" --steps "$4" --plot "docs/img/trade-sweep-$1.svg" 2>/dev/null
  echo
}
sweep world_scale WorldView world_scale=1e-6..1e6:log 13
sweep world_offset WorldView world_offset=1..1e6:log 13
sweep light_angle PerPixel light_angle=0..90 10
sweep exponent Uniform SpecularPower=1..1000:log 10
sweep camera_distance PerPixel camera_distance=1.2..100:log 9

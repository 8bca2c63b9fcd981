// flags: /T ps_2_0 /E main
#include "x1508_include_cycle.hlsl"
float4 main() : COLOR { return 1; }

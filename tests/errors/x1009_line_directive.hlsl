// flags: /T ps_2_0 /E main
#line 100 "renamed.hlsl"
float4 main() : COLOR { return y; }

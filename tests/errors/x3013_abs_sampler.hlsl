// flags: /T ps_2_0 /E main
sampler2D s;
float4 main() : COLOR { return abs(s); }

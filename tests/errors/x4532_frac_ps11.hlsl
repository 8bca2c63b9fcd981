// flags: /T ps_1_1 /E main
float4 main(float4 c : COLOR0) : COLOR { return frac(c); }

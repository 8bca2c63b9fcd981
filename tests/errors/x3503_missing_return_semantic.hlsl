// flags: /T ps_2_0 /E main
float4 main(float4 c : COLOR0) { return c; }

// flags: /T ps_1_4 /E main
float4 main(float4 c : COLOR0) : COLOR { return exp2(c); }

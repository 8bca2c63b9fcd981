// flags: /T ps_1_1 /E main
float4 main(float4 c : COLOR0, float4 d : COLOR1) : COLOR { return dot(c, d); }

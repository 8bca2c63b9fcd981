// flags: /T ps_2_0 /E main
float4 main() : COLOR { float4 c = 0; c.xx = float2(1, 2); return c; }

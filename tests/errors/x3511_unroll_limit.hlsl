// flags: /T ps_2_0 /E main
float4 main(float4 c : COLOR0) : COLOR { float4 r = 0; [unroll(2)] for (int i = 0; i < 100; i++) { if (c.x > 2) break; r += c; } return r; }

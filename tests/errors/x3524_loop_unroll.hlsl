// flags: /T ps_3_0 /E main
float4 main(float4 c : COLOR0) : COLOR { float4 r = 0; [loop][unroll] for (int i = 0; i < 4; i++) r += c; return r; }

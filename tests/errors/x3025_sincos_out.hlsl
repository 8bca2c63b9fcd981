// flags: /T ps_2_0 /E main
float4 main(float4 c : COLOR0) : COLOR { float s; sincos(c.x, s, 1.0); return s; }

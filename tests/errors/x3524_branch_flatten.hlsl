// flags: /T ps_3_0 /E main
float4 main(float4 c : COLOR0) : COLOR { float4 r = c; [flatten] [branch] if (c.x > 0.5) r = 1; return r; }

// flags: /T ps_2_0 /E main
float f(float x) { x = x * 2; }
float4 main(float4 c : COLOR0) : COLOR { return f(c.x); }

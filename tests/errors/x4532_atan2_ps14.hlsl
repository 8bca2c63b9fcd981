// flags: /T ps_1_4 /E main
float4 main(float4 c : COLOR0) : COLOR { return float4(atan2(c.x, c.y), fmod(c.z, c.w), 0, 1); }

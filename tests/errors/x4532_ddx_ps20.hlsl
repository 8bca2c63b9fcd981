// flags: /T ps_2_0 /E main
// ddx needs gradient instructions (ps_2_a, ps_2_x with the caps, ps_3_0); ps_2_0 has none
float4 main(float2 uv : TEXCOORD0) : COLOR { return float4(ddx(uv), 0, 1); }

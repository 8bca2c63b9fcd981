// flags: /T ps_2_0 /E main
float4 main(float4 a : TEXCOORD0) : COLOR { return lerp(a, a, a, a); }

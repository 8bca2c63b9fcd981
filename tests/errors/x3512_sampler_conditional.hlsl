// flags: /T ps_2_0 /E main
// A conditional on a run-time value cannot choose between samplers (D3D9 has no run-time sampler choice).
sampler2D A;
sampler2D B;
float4 c;
float4 main(float2 uv : TEXCOORD0) : COLOR { sampler2D s = c.x > 0 ? A : B; return tex2D(s, uv); }

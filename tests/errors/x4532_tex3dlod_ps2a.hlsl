// flags: /T ps_2_a /E main
// texldl is ps_3_0 and vs_3_0 only
sampler3D s;
float4 main(float4 t : TEXCOORD0) : COLOR { return tex3Dlod(s, t); }

// flags: /T ps_2_0 /E main
// tex3D takes a sampler3D (or an untyped sampler), not a sampler2D
sampler2D s;
float4 main(float3 t : TEXCOORD0) : COLOR { return tex3D(s, t); }

// flags: /T ps_2_0 /E main
// a struct uniform with a sampler array member: not supported (a plain sampler member has a sampler register of
// its own: docs/language.md; arrays of samplers in structs, and arrays of structs with samplers, do not)
struct Surface { float4 tint; sampler2D maps[2]; };
Surface s;
float4 main(float2 uv : TEXCOORD0) : COLOR { return s.tint; }

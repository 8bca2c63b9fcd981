// flags: /T ps_2_0 /E main
// a struct uniform with a sampler member: not supported (docs/language.md: the native compiler's register
// assignment for objects inside structs is not reproduced)
struct Surface { float4 tint; sampler2D map; };
Surface s;
float4 main(float2 uv : TEXCOORD0) : COLOR { return s.tint; }

// flags: /T ps_1_4 /E main
// sampler members of a struct uniform have their own registers from ps_2_0; ps_1_x ties samplers to texture
// stages, which hlslc does not do for them
struct S { float4 tint; sampler2D map; };
S a;
float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(a.map, uv) * a.tint; }

// flags: /T fx_2_0
// A struct parameter with a sampler member: the shaders compile (the sampler has its own register), but the
// effect binary has no value layout for an object inside a struct value: X9001 at the parameter.
struct Mat { float4 tint; sampler2D tex; };
Mat m;
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(m.tex, uv) * m.tint; }
technique T { pass P { PixelShader = compile ps_2_0 PS(); } }

// reflect-bytecode: /E main /T ps_2_0
// Sampler members of a struct uniform (issue 8): two constant-table entries named m, as vkd3d's writer emits one
// per register set a variable uses: FLOAT4 c0 count 2 (tint c0, k c1: a sampler takes no float register) and
// SAMPLER s0 count 2 (tex s0, env s1, in member order), both of the struct type: class struct, type void, Rows 1,
// Columns 4 + 1 + 1 + 1 = 7 (a sampler member counts one), 4 members; tex class object type sampler2D (12), env
// samplerCUBE (14). The shader declares s0 2d and s1 cube.
struct Mat { float4 tint; sampler2D tex; float k; samplerCUBE env; };
Mat m;
float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(m.tex, uv) * m.tint + texCUBE(m.env, float3(uv, 1)) * m.k; }

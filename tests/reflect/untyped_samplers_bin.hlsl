// reflect-bytecode: /E main /T ps_2_0
// Untyped samplers take their constant-table type from what samples them (issue 8; as the native compiler does
// in Wine's d3dcompiler constant-table test): vol by tex3D is sampler3D, env by texCUBE samplerCUBE, flat by
// tex2D sampler2D; a declared sampler2D stays sampler2D.
sampler vol;
sampler env;
sampler flat;
sampler2D decl2d;
float4 main(float3 t : TEXCOORD0) : COLOR
{
    return tex3D(vol, t) + texCUBE(env, t) + tex2D(flat, t.xy) + tex2D(decl2d, t.yx);
}

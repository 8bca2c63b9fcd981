// Every sampling form and the derivatives: texld for tex1D (dcl_2d: D3D9 has no 1D texture type), tex3D
// (dcl_volume) and texCUBE (dcl_cube); texldp (proj), texldb (bias), texldl (lod), texldd (grad and the
// 4-argument forms), dsx/dsy (ddx, ddy, fwidth = abs(ddx) + abs(ddy)).
sampler1D Ramp;
sampler2D Color;
sampler3D Noise;
samplerCUBE Env;
float4 K;

// ps_2_0: plain, projected and biased sampling of every dimension
float4 PS20(float4 t : TEXCOORD0, float4 w : TEXCOORD1) : COLOR
{
    float4 c = tex1D(Ramp, t.x) * tex2D(Color, t.xy) + tex3D(Noise, t.xyz) * texCUBE(Env, w.xyz);
    return c + tex2Dproj(Color, t) * tex3Dproj(Noise, w) + texCUBEbias(Env, float4(w.xyz, K.y));
}

// ps_2_a: the gradient instructions
float4 PSGRAD(float4 t : TEXCOORD0) : COLOR
{
    float2 dx = ddx(t.xy), dy = ddy(t.xy);
    return tex2Dgrad(Color, t.xy, dx * K.x, dy * K.x) + tex2D(Color, t.zw, dx, dy) + float4(fwidth(t.xy), 0, 0);
}

// ps_3_0: all of them, texldl included
float4 PS30(float4 t : TEXCOORD0, float3 n : TEXCOORD1) : COLOR
{
    float4 c = tex2Dlod(Color, float4(t.xy, 0, K.x)) + tex3Dlod(Noise, float4(t.xyz, K.y));
    c += texCUBEgrad(Env, n, ddx(n), ddy(n)) + tex1Dgrad(Ramp, t.x, K.z, K.w);
    return c + tex2Dproj(Color, t) + tex3Dbias(Noise, t);
}

// vs_3_0: texldl only
float4 VS30(float4 p : POSITION, float2 uv : TEXCOORD0, out float4 c : COLOR0) : POSITION
{
    c = tex2Dlod(Color, float4(uv, 0, 0)) + texCUBElod(Env, float4(p.xyz, 2)) + tex1Dlod(Ramp, K);
    return p + tex3Dlod(Noise, float4(p.xyz, 0));
}

// /Od implies /Gfp, as in fxc: at ps_3_0 the if on a computed condition stays an if_comp and the small loop
// stays a loop instead of being flattened and unrolled (compare flow_default_ps30.hlsl, the default policy).
float4 Tint;
float Threshold;

float4 main(float2 uv : TEXCOORD0, float4 shade : COLOR0) : COLOR
{
    float4 c = shade;
    if (shade.r > Threshold)
        c *= Tint;
    for (int i = 0; i < 3; i++)
        c.rgb = c.rgb * 0.5 + uv.x;
    return c;
}

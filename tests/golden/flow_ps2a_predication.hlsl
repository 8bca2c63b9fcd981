// ps_2_a predication: an if on a computed condition around a texture read becomes setp_comp + (p0) / (!p0)
// (ps_2_a has static flow control and predication, no if_comp).
sampler2D Tex;
float4 Fallback;

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 c;
    [branch] if (uv.x > 0.5)
        c = tex2D(Tex, uv) * 2;
    else
        c = Fallback;
    return c;
}

// ps_3_0: a texture read with a computed coordinate inside a branch on a computed condition is moved before the
// branch (warning X4121, as fxc), since gradients are undefined in divergent flow control.
sampler2D Tex;
float4 Scale;

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 c = 0;
    float2 p = uv * Scale.xy;
    [branch] if (uv.x > 0.25)
        c = tex2D(Tex, p);
    return c;
}

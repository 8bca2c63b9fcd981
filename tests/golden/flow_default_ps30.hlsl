// The default compile (no /Gfa, no /Gfp) at ps_3_0, as fxc chooses (docs/flow-control.md): an if on a bool
// uniform stays `if b#`, a loop over an int uniform cannot be unrolled and stays `rep i#`, [branch] on a computed
// condition is `if_comp`, and an if without an attribute on a computed condition is flattened.
bool UseTint;
int Taps;
float4 Tint;
float4 Offset;
sampler2D Tex;

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 c = tex2D(Tex, uv);
    float4 acc = 0;
    for (int i = 0; i < Taps; i++)
        acc += Offset * c.x;
    if (UseTint)
        acc *= Tint;
    [branch] if (uv.y < 0.5)
        acc.w += 1;
    if (uv.x > 0.25)
        acc.z = c.y;
    return acc;
}

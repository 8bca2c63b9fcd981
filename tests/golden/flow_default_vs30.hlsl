// The default compile at vs_3_0: a [loop] with a constant count whose counter indexes a uniform array is
// `loop aL` (c[aL + n]), a loop over an int uniform cannot be unrolled and stays `rep i#` (the counter in a
// temporary for mova a0.x), and an if on a bool uniform is `if b#`.
float4x4 WorldViewProj;
int LightCount;
bool Fog;
float4 Weights[4];
float3 LightDir[8];
float4 LightColor[8];
struct VS_OUT { float4 pos : POSITION; float4 color : COLOR0; float fog : FOG; };
VS_OUT main(float4 pos : POSITION, float3 normal : NORMAL)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    float4 c = 0;
    [loop] for (int k = 0; k < 4; k++)
        c += Weights[k] * pos.x;
    for (int i = 0; i < LightCount; i++)
        c += LightColor[i] * max(dot(normal, LightDir[i]), 0);
    o.fog = 1;
    if (Fog)
        o.fog = saturate(o.pos.z * 0.01);
    o.color = c;
    return o;
}

// The default compile at vs_2_0 (static flow control only): fxc flattens an if on a bool uniform here (the
// BasicHLSL listing: the bool in a float register, the if as mul/mad), so does hlslc; a loop over an int uniform
// cannot be unrolled and stays `rep i#`; [branch] on a bool uniform is `if b#`; [branch] on a computed
// condition cannot be kept at vs_2_0 (warning X3554) and is flattened.
float4x4 WorldViewProj;
int LightCount;
bool Animate;
bool Tint;
float4 Wave;
float3 LightDir[4];
float4 LightColor[4];
struct VS_OUT { float4 pos : POSITION; float4 color : COLOR0; };
VS_OUT main(float4 pos : POSITION, float3 normal : NORMAL)
{
    VS_OUT o;
    float4 p = pos;
    if (Animate)
        p += Wave * pos.y;
    o.pos = mul(p, WorldViewProj);
    float4 c = 0;
    for (int i = 0; i < LightCount; i++)
        c += LightColor[i] * max(dot(normal, LightDir[i]), 0);
    [branch] if (Tint)
        c *= float4(1, 0.5, 0.25, 1);
    [branch] if (pos.x > 0)
        c.w = 0.5;
    o.color = c;
    return o;
}

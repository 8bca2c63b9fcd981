// vs_2_0 static flow control: a loop over an int uniform count (rep/loop i#), the light arrays read through aL,
// and an if on a bool uniform (if b#).
float4x4 WorldViewProj;
int LightCount;
bool Tint;
float3 LightDir[4];
float4 LightColor[4];

struct VS_OUT
{
    float4 pos : POSITION;
    float4 color : COLOR0;
};

VS_OUT main(float4 pos : POSITION, float3 normal : NORMAL)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    float4 c = 0;
    [loop] for (int i = 0; i < LightCount; i++)
        c += LightColor[i] * max(dot(normal, LightDir[i]), 0);
    if (Tint)
        c *= float4(1, 0.5, 0.25, 1);
    o.color = c;
    return o;
}

// vs_2_0 static flow control: a counted loop over an int uniform (rep i#, the counter in a temporary for mova a0.x
// indexing two constant arrays) and an if on a bool uniform (if b#).
float4x4 WorldViewProj;
int LightCount;
bool Tint;
float3 LightDir[4];
float4 LightColor[4];
struct VS_OUT { float4 pos : POSITION; float4 color : COLOR0; };
VS_OUT main(float4 pos : POSITION, float3 normal : NORMAL)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    float4 c = 0;
    [loop] for (int i = 0; i < LightCount; i++)
        c += LightColor[i] * max(dot(normal, LightDir[i]), 0);
    [branch] if (Tint)
        c *= float4(1, 0.5, 0.25, 1);
    o.color = c;
    return o;
}

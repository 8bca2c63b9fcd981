// vs_3_0: a loop over an int uniform count (rep i#) reading a constant array by the counter (a temporary counts
// it, mova a0.x indexes), and a static if on a bool uniform (if b#).
float4x4 WorldViewProj;
int LightCount;
bool Tint;
float4 LightColor[4];

struct VS_OUT
{
    float4 pos : POSITION;
    float4 color : COLOR0;
};

VS_OUT main(float4 pos : POSITION)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    float4 c = 0;
    for (int i = 0; i < LightCount; i++)
    {
        c += LightColor[i];
    }
    [branch] if (Tint)
        c *= float4(1, 0.5, 0.25, 1);
    o.color = c;
    return o;
}

// vs_2_a dynamic flow control: an if on a computed condition (if_comp) and a loop left by a break (break_comp).
float4x4 WorldViewProj;
int Steps;
float4 Step;

struct VS_OUT
{
    float4 pos : POSITION;
    float4 color : COLOR0;
};

VS_OUT main(float4 pos : POSITION, float4 color : COLOR0)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    float4 c = color;
    [branch] if (pos.y > 0)
        c = c.bgra;
    else
        c = 1 - c;
    float4 acc = 0;
    [loop] for (int i = 0; i < Steps; i++)
    {
        acc += Step;
        if (acc.x > 1)
            break;
    }
    o.color = c * acc;
    return o;
}

// sin/cos in a vertex shader: vs_2_0 uses the sincos macro with its two constant registers, vs_1_1 (no sincos)
// the macro's polynomial.
float4x4 WorldViewProj;
float Time;
struct VS_OUT { float4 pos : POSITION; float4 color : COLOR0; };
VS_OUT main(float4 pos : POSITION)
{
    VS_OUT o;
    float4 p = pos;
    p.y += sin(pos.x + Time) * 0.25;
    o.pos = mul(p, WorldViewProj);
    o.color = float4(cos(Time), sin(Time), 0, 1);
    return o;
}

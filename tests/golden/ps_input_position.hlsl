// A pixel shader whose input is the vertex shader's output struct, POSITION included, as 2004-era effects
// write it: fxc ignores the POSITION member while the pixel shader does not read it (ps_1_x, ps_2_x).
float4x4 matWVP;
sampler2D Base;
struct VS_OUTPUT
{
    float4 Pos   : POSITION;
    float2 Tex   : TEXCOORD0;
    float4 Color : COLOR0;
};
VS_OUTPUT VS(float4 p : POSITION, float2 t : TEXCOORD0, float4 c : COLOR0)
{
    VS_OUTPUT o;
    o.Pos = mul(p, matWVP);
    o.Tex = t;
    o.Color = c;
    return o;
}
float4 PS(VS_OUTPUT i) : COLOR
{
    return tex2D(Base, i.Tex) * i.Color;
}

// Ambient lighting (W. Engel, "Implementing Lighting Models With HLSL", 2003, page 1): I = Aintensity * Acolor.
float4x4 matWorldViewProj;

static const float Aintensity = 0.5;
static const float4 Acolor = { 1.0, 0.15, 0.15, 1.0 };

struct VS_OUTPUT
{
    float4 Pos : POSITION;
};

VS_OUTPUT VS(float4 Pos : POSITION)
{
    VS_OUTPUT Out = (VS_OUTPUT)0;
    Out.Pos = mul(Pos, matWorldViewProj); // transform Position
    return Out;
}

float4 PS() : COLOR
{
    return Aintensity * Acolor;
}

technique Ambient
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

technique Ambient_VS20
{
    pass P0
    {
        VertexShader = compile vs_2_0 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

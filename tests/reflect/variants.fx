// reflect: /T fx_2_0
// One vertex shader compiled three ways from uniform arguments (literals fold away and leave no constant; a
// global argument binds the parameter), and pass states written as numbers, vectors and expressions.
float4x4 WorldViewProj : WORLDVIEWPROJECTION;
float4 GlowColor = {1, 0.5, 0, 1};
float4 Tint = float4(0.9, 0.9, 1, 1);
texture GlowMap;

float4 VS(uniform int lights, uniform float4 colour, float4 pos : POSITION, out float4 oColor : COLOR0) : POSITION
{
    oColor = colour * (lights > 1 ? 0.5 : 1);
    return mul(pos, WorldViewProj);
}

float4 PS(float4 c : COLOR0) : COLOR
{
    return c;
}

technique Variants
{
    pass One
    {
        VertexShader = compile vs_1_1 VS(1, GlowColor);
        PixelShader = compile ps_2_0 PS();
    }
    pass Two <float Weight = -0.25; float3 Axis = {0, 1, 0}; bool Enabled = 1;>
    {
        AlphaBlendEnable = TRUE;
        SrcBlend = SrcAlpha;
        DestBlend = InvSrcAlpha;
        AlphaRef = 0x80;
        FogColor = float4(1, 0, 0, 1);
        PointScale_A = 1.0 / 4;
        Texture[0] = <GlowMap>;
        VertexShader = compile vs_2_0 VS(2, Tint);
        PixelShader = NULL;
    }
}

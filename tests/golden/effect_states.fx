// The effect binary's golden listing (hlslc /T fx_2_0 /Fo, then hlslc disasm): parameters with defaults,
// semantics and annotations, a sampler with its states, render, texture-stage and light states in passes.
float4x4 WorldViewProj : WORLDVIEWPROJECTION;
float4 Tint <string UIName = "Tint"; float UIMin = 0; float UIMax = 1;> = {1, 0.5, 0.25, 1};
float Bias = -0.5;
int Steps = 3;
bool UseFog = true;
string Author = "hlslc tests";
texture DiffuseMap;
sampler2D DiffuseSampler = sampler_state
{
    Texture = <DiffuseMap>;
    MinFilter = Linear;
    MagFilter = Anisotropic;
    AddressU = Clamp;
    AddressV = Mirror;
    MaxAnisotropy = 4;
    MipMapLodBias = 0.25;
};

struct VS_OUT
{
    float4 pos : POSITION;
    float2 uv : TEXCOORD0;
};

VS_OUT VS(float4 pos : POSITION, float2 uv : TEXCOORD0)
{
    VS_OUT o;
    o.pos = mul(pos, WorldViewProj);
    o.uv = uv;
    return o;
}

float4 PS(float2 uv : TEXCOORD0) : COLOR
{
    return tex2D(DiffuseSampler, uv) * Tint + Bias;
}

technique Blended <string Description = "alpha blended, no depth writes";>
{
    pass Opaque <int Order = 0;>
    {
        ZEnable = true;
        ZWriteEnable = true;
        CullMode = CCW;
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
    pass Translucent
    {
        AlphaBlendEnable = true;
        SrcBlend = SrcAlpha;
        DestBlend = InvSrcAlpha;
        BlendOp = Add;
        ZWriteEnable = false;
        ZFunc = LessEqual;
        ColorWriteEnable = Red | Green | Blue;
        StencilEnable = true;
        StencilPass = Replace;
        StencilRef = 7;
        FogStart = 10.5;
        ColorOp[0] = Modulate;
        ColorArg1[0] = Texture;
        LightEnable[2] = false;
        LightType[2] = Spot;
        LightDiffuse[2] = float4(1, 0.5, 0, 1);
        Texture[0] = <DiffuseMap>;
        MinFilter[0] = Point;
        VertexShader = compile vs_2_0 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

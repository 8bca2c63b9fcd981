// A glossy, textured material as a 2004 demo would ship it: tweakables with UI annotations for the artist
// tool, a light struct, a bone-palette array, a cube map and two techniques (SM2 and a SM1 fallback).
// reflect: (no options: the effect)

string Description = "Glossy textured surface with an environment reflection";

float4x4 WorldViewProj : WORLDVIEWPROJECTION;
float4x4 World : WORLD;
row_major float4x3 BoneMatrix[4] : BONES;

float3 LightDir : DIRECTION <
    string UIName = "Light direction";
    string Object = "DirectionalLight";
> = {0.577f, -0.577f, 0.577f};

float4 DiffuseColor <
    string UIName = "Diffuse";
    string UIWidget = "color";
> = {0.8f, 0.7f, 0.6f, 1.0f};

float SpecularPower <
    string UIName = "Specular power";
    string UIWidget = "slider";
    float UIMin = 1.0;
    float UIMax = 128.0;
    float UIStep = 1;
> = 32.0f;

bool UseEnvironment <
    string UIName = "Reflect the environment";
> = true;

int Passes <
    string UIName = "Blur passes";
    int UIMin = 0;
    int UIMax = 4;
> = 2;

struct LightInfo
{
    float3 Position;
    float4 Color;
    float Range;
};
LightInfo PointLight;

static const float Ambient = 0.15f;

texture DiffuseMap <
    string ResourceName = "stones.dds";
    string UIName = "Diffuse map";
>;
textureCUBE EnvironmentMap <
    string ResourceName = "sky.dds";
    string ResourceType = "Cube";
>;

sampler2D DiffuseSampler = sampler_state
{
    Texture = <DiffuseMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Point;
    AddressU = Wrap;
    AddressV = Wrap;
};

samplerCUBE EnvironmentSampler = sampler_state
{
    Texture = <EnvironmentMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    AddressU = Clamp;
};

struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float2 Tex : TEXCOORD0;
    float3 Normal : TEXCOORD1;
    float4 Diffuse : COLOR0;
};

VS_OUTPUT VS(float4 Pos : POSITION, float3 Normal : NORMAL, float2 Tex : TEXCOORD0)
{
    VS_OUTPUT Out;
    Out.Pos = mul(Pos, WorldViewProj);
    Out.Normal = mul(Normal, (float3x3)World);
    Out.Tex = Tex;
    Out.Diffuse = DiffuseColor * saturate(dot(Out.Normal, -LightDir)) + Ambient;
    return Out;
}

float4 PS(float2 Tex : TEXCOORD0, float3 Normal : TEXCOORD1, float4 Diffuse : COLOR0) : COLOR
{
    float4 base = tex2D(DiffuseSampler, Tex) * Diffuse;
    float4 env = texCUBE(EnvironmentSampler, Normal);
    return base + env * (SpecularPower / 128.0f);
}

float4 PS11(float2 Tex : TEXCOORD0, float4 Diffuse : COLOR0) : COLOR
{
    return tex2D(DiffuseSampler, Tex) * Diffuse;
}

technique Glossy <
    string Script = "Pass=P0;";
    int Order = 1;
>
{
    pass P0 <
        string Comment = "base pass";
    >
    {
        ZEnable = true;
        ZWriteEnable = true;
        CullMode = CCW;
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

technique Fallback
{
    pass P0
    {
        AlphaBlendEnable = false;
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_1_1 PS11();
    }
    pass Additive
    {
        AlphaBlendEnable = true;
        SrcBlend = One;
        DestBlend = One;
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_1_1 PS11();
    }
}

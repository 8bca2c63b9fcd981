// Phong specular lighting, six ways (for hlslc trade): the article's Phong (W. Engel, "Implementing Lighting
// Models With HLSL", 2003) per vertex and per pixel, normalised in the vertex shader only or again per pixel, in
// float and in half, the specular power from a lookup texture instead of pow, and the view vector computed per
// pixel from the world position. EXPONENT (a /D define; 8 as in the article) is the specular exponent; the
// uniform SpecularPower is the one the Uniform technique reads (for sweeps of the exponent).
#ifndef EXPONENT
#define EXPONENT 8
#endif

float4x4 matWorldViewProj;
float4x4 matWorld;
float4 vecLightDir;
float4 vecEye;
float SpecularPower = 8;

texture PowTex;
sampler PowLut = sampler_state
{
    Texture = <PowTex>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = None;
    AddressU = Clamp;
    AddressV = Clamp;
};

struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float3 Light : TEXCOORD0;
    float3 Norm : TEXCOORD1;
    float3 View : TEXCOORD2;
};

// The article's vertex shader (its PosWorld is normalised, which only a unit sphere at the origin forgives).
VS_OUTPUT VS(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_OUTPUT Out = (VS_OUTPUT)0;
    Out.Pos = mul(Pos, matWorldViewProj);
    Out.Light = vecLightDir;
    float3 PosWorld = normalize(mul(Pos, matWorld));
    Out.View = vecEye - PosWorld;
    Out.Norm = mul(Normal, matWorld);
    return Out;
}

// The article's pixel shader.
float4 PS(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1, float3 View : TEXCOORD2) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    float3 Normal = normalize(Norm);
    float3 LightDir = normalize(Light);
    float3 ViewDir = normalize(View);
    float4 diff = saturate(dot(Normal, LightDir));
    float3 Reflect = normalize(2 * diff * Normal - LightDir);
    float4 specular = pow(saturate(dot(Reflect, ViewDir)), EXPONENT);
    return ambient + diffuse * diff + specular;
}

// The same in half.
half4 PS_Half(half3 Light : TEXCOORD0, half3 Norm : TEXCOORD1, half3 View : TEXCOORD2) : COLOR
{
    half4 diffuse = {1.0h, 0.0h, 0.0h, 1.0h};
    half4 ambient = {0.1h, 0.0h, 0.0h, 1.0h};
    half3 Normal = normalize(Norm);
    half3 LightDir = normalize(Light);
    half3 ViewDir = normalize(View);
    half4 diff = saturate(dot(Normal, LightDir));
    half3 Reflect = normalize(2 * diff * Normal - LightDir);
    half4 specular = pow(saturate(dot(Reflect, ViewDir)), EXPONENT);
    return ambient + diffuse * diff + specular;
}

// Normalised once per vertex: the pixel shader trusts the interpolated vectors (short between vertices).
VS_OUTPUT VS_Normalized(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_OUTPUT Out = (VS_OUTPUT)0;
    Out.Pos = mul(Pos, matWorldViewProj);
    Out.Light = normalize(vecLightDir.xyz);
    float3 PosWorld = normalize(mul(Pos, matWorld));
    Out.View = normalize(vecEye - PosWorld);
    Out.Norm = normalize(mul(Normal, matWorld));
    return Out;
}

float4 PS_NoNormalize(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1, float3 View : TEXCOORD2) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    float4 diff = saturate(dot(Norm, Light));
    float3 Reflect = 2 * diff * Norm - Light;
    float4 specular = pow(saturate(dot(Reflect, View)), EXPONENT);
    return ambient + diffuse * diff + specular;
}

// The specular power from a lookup texture (PowTex: u^EXPONENT, procedural pow_lut) instead of pow.
float4 PS_Lut(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1, float3 View : TEXCOORD2) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    float3 Normal = normalize(Norm);
    float3 LightDir = normalize(Light);
    float3 ViewDir = normalize(View);
    float4 diff = saturate(dot(Normal, LightDir));
    float3 Reflect = normalize(2 * diff * Normal - LightDir);
    float2 uv = {saturate(dot(Reflect, ViewDir)), 0.5f};
    float4 specular = tex2D(PowLut, uv).x;
    return ambient + diffuse * diff + specular;
}

// The exponent as a uniform (for sweeps: pow with a run-time exponent is log, mul, exp).
float4 PS_Uniform(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1, float3 View : TEXCOORD2) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    float3 Normal = normalize(Norm);
    float3 LightDir = normalize(Light);
    float3 ViewDir = normalize(View);
    float4 diff = saturate(dot(Normal, LightDir));
    float3 Reflect = normalize(2 * diff * Normal - LightDir);
    float4 specular = pow(saturate(dot(Reflect, ViewDir)), SpecularPower);
    return ambient + diffuse * diff + specular;
}

// Per vertex: Gouraud shading of the whole Phong model, the highlight smeared across each triangle.
struct VS_COLOR
{
    float4 Pos : POSITION;
    float4 Color : COLOR0;
};

VS_COLOR VS_PerVertex(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_COLOR Out = (VS_COLOR)0;
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    Out.Pos = mul(Pos, matWorldViewProj);
    float3 Normal2 = normalize(mul(Normal, matWorld));
    float3 LightDir = normalize(vecLightDir.xyz);
    float3 PosWorld = normalize(mul(Pos, matWorld));
    float3 ViewDir = normalize(vecEye - PosWorld);
    float diff = saturate(dot(Normal2, LightDir));
    float3 Reflect = normalize(2 * diff * Normal2 - LightDir);
    float specular = pow(saturate(dot(Reflect, ViewDir)), EXPONENT);
    Out.Color = ambient + diffuse * diff + specular;
    return Out;
}

float4 PS_Color(float4 Color : COLOR0) : COLOR
{
    return Color;
}

// The view vector per pixel from the interpolated world position: right for any object anywhere, and the
// variant whose precision the world scale tests (eye - position cancels in fp24 and fp16 first).
struct VS_WORLD
{
    float4 Pos : POSITION;
    float3 Norm : TEXCOORD1;
    float3 World : TEXCOORD2;
};

VS_WORLD VS_World(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_WORLD Out = (VS_WORLD)0;
    Out.Pos = mul(Pos, matWorldViewProj);
    Out.World = mul(Pos, matWorld);
    Out.Norm = mul(Normal, matWorld);
    return Out;
}

float4 PS_World(float3 Norm : TEXCOORD1, float3 World : TEXCOORD2) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    float3 Normal = normalize(Norm);
    float3 LightDir = normalize(vecLightDir.xyz);
    float3 ViewDir = normalize(vecEye.xyz - World);
    float4 diff = saturate(dot(Normal, LightDir));
    float3 Reflect = normalize(2 * diff * Normal - LightDir);
    float4 specular = pow(saturate(dot(Reflect, ViewDir)), EXPONENT);
    return ambient + diffuse * diff + specular;
}

technique PerVertex
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS_PerVertex();
        PixelShader = compile ps_2_0 PS_Color();
    }
}

technique PerPixel
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

technique PerPixelHalf
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS_Half();
    }
}

technique NormalizeInVS
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS_Normalized();
        PixelShader = compile ps_2_0 PS_NoNormalize();
    }
}

technique PowLookup
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS_Lut();
    }
}

technique WorldView
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS_World();
        PixelShader = compile ps_2_0 PS_World();
    }
}

technique Uniform
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS_Uniform();
    }
}

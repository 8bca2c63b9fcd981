// Diffuse lighting, five ways (for hlslc trade): the article's diffuse (W. Engel, "Implementing Lighting Models
// With HLSL", 2003) lit per vertex and per pixel, with the normal normalised in the vertex shader (as the
// article does) or again in the pixel shader, in float and in half, and the ps_1_4 way: a normalisation cube map
// instead of the arithmetic.
float4x4 matWorldViewProj;
float4x4 matWorld;
float4 vecLightDir;

texture NormCubeTex;
samplerCUBE NormCube = sampler_state
{
    Texture = <NormCubeTex>;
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
};

// The article's vertex shader: the normal normalised per vertex.
VS_OUTPUT VS(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_OUTPUT Out = (VS_OUTPUT)0;
    Out.Pos = mul(Pos, matWorldViewProj);
    Out.Light = vecLightDir;
    Out.Norm = normalize(mul(Normal, matWorld));
    return Out;
}

// The article's pixel shader: the interpolated normal used as it comes (a little short between vertices).
float4 PS(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    return ambient + diffuse * saturate(dot(Light, Norm));
}

// Renormalised per pixel: 2 more slots (nrm is a macro of 3 in ps_2_0).
float4 PS_Normalize(float3 Light : TEXCOORD0, float3 Norm : TEXCOORD1) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    return ambient + diffuse * saturate(dot(Light, normalize(Norm)));
}

// The same in half: every instruction _pp.
half4 PS_Half(half3 Light : TEXCOORD0, half3 Norm : TEXCOORD1) : COLOR
{
    half4 diffuse = {1.0h, 0.0h, 0.0h, 1.0h};
    half4 ambient = {0.1h, 0.0h, 0.0h, 1.0h};
    return ambient + diffuse * saturate(dot(Light, normalize(Norm)));
}

// Per vertex: the whole lighting in the vertex shader, the pixel shader only passes the colour on.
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
    float3 Norm = normalize(mul(Normal, matWorld));
    Out.Color = ambient + diffuse * saturate(dot(vecLightDir, Norm));
    return Out;
}

float4 PS_Color(float4 Color : COLOR0) : COLOR
{
    return Color;
}

// ps_1_4: the interpolated (unnormalised) normal looks up its unit vector in a normalisation cube map, the way
// DX8 cards normalised; the light vector is a constant, so it stays within ps_1_4's [-1, 1].
struct VS_CUBE
{
    float4 Pos : POSITION;
    float3 Norm : TEXCOORD0;
};

VS_CUBE VS_Cube(float4 Pos : POSITION, float3 Normal : NORMAL)
{
    VS_CUBE Out = (VS_CUBE)0;
    Out.Pos = mul(Pos, matWorldViewProj);
    Out.Norm = mul(Normal, matWorld);
    return Out;
}

float4 PS_Cube(float3 Norm : TEXCOORD0) : COLOR
{
    float4 diffuse = {1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    float3 N = texCUBE(NormCube, Norm) * 2 - 1;
    return ambient + diffuse * saturate(dot(vecLightDir, N));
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

technique PerPixelNormalize
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS_Normalize();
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

technique CubeNormalize14
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS_Cube();
        PixelShader = compile ps_1_4 PS_Cube();
    }
}

// Bump mapping with the self-shadowing term (W. Engel, "Implementing Lighting Models With HLSL", 2003, page 3;
// reconstructed from public derivative copies that keep the article's names and comments).
float4x4 matWorldViewProj;
float4x4 matWorld;
float4 vecLightDir;
float4 vecEye;

texture ColorMap;
sampler ColorMapSampler = sampler_state
{
    Texture = <ColorMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
};

texture BumpMap;
sampler BumpMapSampler = sampler_state
{
    Texture = <BumpMap>;
    MinFilter = Linear;
    MagFilter = Linear;
    MipFilter = Linear;
};

struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float2 Tex : TEXCOORD0;
    float3 Light : TEXCOORD1;
    float3 View : TEXCOORD2;
};

VS_OUTPUT VS(float4 Pos : POSITION, float2 Tex : TEXCOORD, float3 Normal : NORMAL, float3 Tangent : TANGENT)
{
    VS_OUTPUT Out = (VS_OUTPUT)0;
    Out.Pos = mul(Pos, matWorldViewProj);   // transform Position

    // compute the 3x3 transform matrix to transform from world space to tangent space
    float3x3 worldToTangentSpace;
    worldToTangentSpace[0] = mul(Tangent, matWorld);
    worldToTangentSpace[1] = mul(cross(Tangent, Normal), matWorld);
    worldToTangentSpace[2] = mul(Normal, matWorld);

    Out.Tex = Tex;
    float3 PosWorld = mul(Pos, matWorld);
    Out.Light = mul(worldToTangentSpace, vecLightDir);   // L
    Out.View = mul(worldToTangentSpace, vecEye - PosWorld);  // V
    return Out;
}

float4 PS(float2 Tex : TEXCOORD0, float3 Light : TEXCOORD1, float3 View : TEXCOORD2) : COLOR
{
    float4 color = tex2D(ColorMapSampler, Tex);                  // fetch color map
    float3 bumpNormal = 2 * (tex2D(BumpMapSampler, Tex) - 0.5);  // bump map
    float3 LightDir = normalize(Light);                          // L
    float3 ViewDir = normalize(View);                            // V
    float4 diff = saturate(dot(bumpNormal, LightDir));           // diffuse component
    float shadow = saturate(4 * diff);                           // compute self-shadowing term
    float3 Reflect = normalize(2 * diff * bumpNormal - LightDir);  // R
    // gloss map in color.w restricts spec reflection
    float4 spec = min(pow(saturate(dot(Reflect, ViewDir)), 3), color.w);
    return 0.2 * color + shadow * (color * diff + spec);
}

technique BumpMapping
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

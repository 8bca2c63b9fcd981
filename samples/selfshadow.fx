// Phong lighting with the self-shadowing term S = saturate(4 * N.L) (W. Engel, "Implementing Lighting Models
// With HLSL", 2003, page 3): I = A + S * (D * N.L + (R.V)^n). The vertex shader is the Phong one.
float4x4 matWorldViewProj;
float4x4 matWorld;
float4 vecLightDir;
float4 vecEye;

struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float3 Light : TEXCOORD0;
    float3 Norm : TEXCOORD1;
    float3 View : TEXCOORD2;
};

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

float4 PS(float3 Light: TEXCOORD0, float3 Norm : TEXCOORD1, float3 View : TEXCOORD2) : COLOR
{
    float4 diffuse = { 1.0f, 0.0f, 0.0f, 1.0f};
    float4 ambient = { 0.1f, 0.0f, 0.0f, 1.0f};

    float3 Normal = normalize(Norm);
    float3 LightDir = normalize(Light);
    float3 ViewDir = normalize(View);
    float4 diff = saturate(dot(Normal, LightDir)); // diffuse component
    float shadow = saturate(4* diff);                // self-shadowing term

    float3 Reflect = normalize(2 * diff * Normal - LightDir);
    float4 specular = pow(saturate(dot(Reflect, ViewDir)), 8);

    return ambient + shadow * (diffuse * diff + specular);
}

technique SelfShadow
{
    pass P0
    {
        VertexShader = compile vs_1_1 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

technique SelfShadow_VS20
{
    pass P0
    {
        VertexShader = compile vs_2_0 VS();
        PixelShader = compile ps_2_0 PS();
    }
}

// A 2004-style skinned, normal-mapped mesh: two bones of three float4 rows each (Bones[b], Bones[b + 1], Bones[b + 2],
// read as c[a0.x + n], c[a0.x + n + 1], c[a0.x + n + 2] from one index), a tangent-space light and eye vector,
// and a pixel shader with a normal map, a half vector and pow specular.
float4x4 WorldViewProj;
float4x4 World;
float3 LightPos;
float3 EyePos;
float4 Bones[60];
sampler2D DiffuseMap;
sampler2D NormalMap;
float4 SpecColor;
float SpecPower;

struct VS_IN { float4 Pos : POSITION; float3 N : NORMAL; float3 T : TANGENT; float2 UV : TEXCOORD0; float4 W : BLENDWEIGHT; float4 I : BLENDINDICES; };
struct VS_OUT { float4 Pos : POSITION; float2 UV : TEXCOORD0; float3 L : TEXCOORD1; float3 V : TEXCOORD2; };

VS_OUT VS(VS_IN In)
{
    VS_OUT Out;
    int4 idx = D3DCOLORtoUBYTE4(In.I);
    float4 p = 0;
    float3 n = 0, t = 0;
    for (int k = 0; k < 2; k++) {
        int b = idx[k] * 3;
        float3x4 m = float3x4(Bones[b], Bones[b + 1], Bones[b + 2]);
        p.xyz += mul(m, In.Pos) * In.W[k];
        n += mul((float3x3)m, In.N) * In.W[k];
        t += mul((float3x3)m, In.T) * In.W[k];
    }
    p.w = 1;
    Out.Pos = mul(p, WorldViewProj);
    float3 wp = mul(p, World).xyz;
    float3 B = cross(n, t);
    float3x3 tbn = float3x3(t, B, n);
    Out.L = mul(tbn, LightPos - wp);
    Out.V = mul(tbn, EyePos - wp);
    Out.UV = In.UV;
    return Out;
}

float4 PS(float2 uv : TEXCOORD0, float3 L : TEXCOORD1, float3 V : TEXCOORD2) : COLOR
{
    float3 n = tex2D(NormalMap, uv).xyz * 2 - 1;
    float3 l = normalize(L);
    float3 v = normalize(V);
    float3 h = normalize(l + v);
    float4 base = tex2D(DiffuseMap, uv);
    float d = saturate(dot(n, l));
    float s = pow(saturate(dot(n, h)), SpecPower);
    return base * d + SpecColor * s;
}

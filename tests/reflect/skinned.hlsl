// reflect: /E VS /T vs_2_0
// Four-bone skinning, one shader: a palette array at a fixed register, column-major and row-major matrices,
// int and bool constants, and a parameter the shader does not use (no register).
float4x4 ViewProj : VIEWPROJECTION;
row_major float4x3 Palette[8] : register(c10);
float4 LightPos = {0, 10, -5, 1};
float3 Unused = {1, 2, 3};
int BoneCount = 4;
bool Fog : register(b2) = false;

struct VS_IN
{
    float4 Pos : POSITION;
    float4 Weights : BLENDWEIGHT;
    float4 Indices : BLENDINDICES;
    float3 Normal : NORMAL;
    float2 Tex : TEXCOORD0;
};

struct VS_OUT
{
    float4 Pos : POSITION;
    float2 Tex : TEXCOORD0;
    float4 Color : COLOR0;
    float FogDist : FOG;
};

VS_OUT VS(VS_IN i)
{
    VS_OUT o;
    float3 p = mul(i.Pos, Palette[0]) * i.Weights.x + mul(i.Pos, Palette[1]) * i.Weights.y;
    o.Pos = mul(float4(p, 1), ViewProj);
    o.Tex = i.Tex;
    float3 l = normalize(LightPos.xyz - p);
    o.Color = saturate(dot(i.Normal, l)) * (BoneCount > 2 ? 1 : 0.5);
    o.FogDist = Fog ? o.Pos.z : 0;
    return o;
}

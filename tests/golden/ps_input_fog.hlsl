// The vs_1_1 output struct of a fogged effect, FOG and PSIZE members included, reused as the pixel shader's
// input: like POSITION (ps_input_position.hlsl), the vertex-shader-only members are ignored while the pixel
// shader below ps_3_0 does not read them; reading one is X4502 (tests/errors/x4502_fog_read_ps20.hlsl).
float4x4 matWVP;
float FogEnd = 200;
sampler2D Base;
struct VS_OUTPUT
{
    float4 Pos  : POSITION;
    float2 Tex  : TEXCOORD0;
    float  Fog  : FOG;
    float  Size : PSIZE;
};
VS_OUTPUT VS(float4 p : POSITION, float2 t : TEXCOORD0)
{
    VS_OUTPUT o;
    o.Pos = mul(p, matWVP);
    o.Tex = t;
    o.Fog = saturate(1 - o.Pos.z / FogEnd);
    o.Size = 1;
    return o;
}
float4 PS(VS_OUTPUT i) : COLOR
{
    return tex2D(Base, i.Tex);
}

// vs_1_1 relative addressing: two-bone skinning, each bone a float4x3 (3 registers) picked by a run-time index:
// mov a0.x and c[a0.x + n].
float4x4 ViewProj;
float4x3 Bones[20];

struct VS_OUT
{
    float4 pos : POSITION;
    float4 color : COLOR0;
};

VS_OUT main(float4 pos : POSITION, float2 weights : BLENDWEIGHT, float2 indices : BLENDINDICES)
{
    VS_OUT o;
    float3 p = mul(pos, Bones[indices.x]) * weights.x;
    p += mul(pos, Bones[indices.y]) * weights.y;
    o.pos = mul(float4(p, 1), ViewProj);
    o.color = float4(weights, 0, 1);
    return o;
}

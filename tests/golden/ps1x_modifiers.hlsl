// ps_1_x source and result modifiers and co-issue: _bx2, 1 - x, _x2, +alpha
sampler2D s;
float4 k; float4 j;
float4 main(float2 uv : TEXCOORD0, float4 c : COLOR0) : COLOR
{
    float3 n = 2 * (tex2D(s, uv) - 0.5);       // _bx2
    float3 inv = 1 - c.rgb;                      // 1 - x
    float3 rgb = saturate(dot(n, k.xyz)) * inv;
    float a = c.a * j.a;
    return float4(rgb * 2, a);                  // _x2 on the rgb, co-issued alpha
}

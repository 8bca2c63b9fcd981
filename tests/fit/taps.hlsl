// Five taps of one texture around the interpolated coordinate (a blur kernel): every coordinate is computed from
// t0 and a constant, never from a texture read, so at ps_2_0 these are first-order dependent reads (the fit
// report says "order 1/3"); the allocator may reuse a sampled register for the next coordinate, whose
// components the read uses are then written anew (the checker counts per component: 2 temps).
// The sixth read takes its coordinate from a sample that is itself not dependent: first order too.
sampler2D Image;
sampler2D Offsets;
float2 TapOffset[5];

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 sum = 0;
    for (int i = 0; i < 5; i++)
        sum += tex2D(Image, uv + TapOffset[i]);
    return sum * 0.2;
}

float4 warped(float2 uv : TEXCOORD0) : COLOR
{
    float4 sum = 0;
    for (int i = 0; i < 5; i++)
        sum += tex2D(Image, uv + TapOffset[i]);
    float2 warp = tex2D(Offsets, uv).xy;
    return sum * 0.2 + tex2D(Image, uv + warp);
}

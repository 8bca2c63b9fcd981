// flags: /T vs_3_0 /E main
// Vertex shaders sample with tex2Dlod (texldl) only: plain tex2D has no vs_3_0 instruction.
sampler2D HeightMap;
float4 main(float4 p : POSITION, float2 uv : TEXCOORD0) : POSITION
{
    p.y += tex2D(HeightMap, uv).r;
    return p;
}

// a 2004-style material switch: 4 cases and a default, every section ending in its break (issue 8). fxc compiles
// it as an if / else-if chain of equality tests; its twin switch_material_ifchain.hlsl is that chain written by
// hand, and the two listings must have the same slot count.
int materialId;
float4 baseColor;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 c;
    switch (materialId)
    {
    case 0: c = baseColor; break;
    case 1: c = baseColor * uv.x; break;
    case 2: c = float4(uv, 0, 1); break;
    case 3: c = baseColor.zyxw * 0.5; break;
    default: c = float4(1, 0, 1, 1); break;
    }
    return c;
}

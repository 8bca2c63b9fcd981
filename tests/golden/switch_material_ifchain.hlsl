// switch_material.hlsl written as an if / else-if chain: it must not take fewer slots than the switch
int materialId;
float4 baseColor;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 c;
    if (materialId == 0) c = baseColor;
    else if (materialId == 1) c = baseColor * uv.x;
    else if (materialId == 2) c = float4(uv, 0, 1);
    else if (materialId == 3) c = baseColor.zyxw * 0.5;
    else c = float4(1, 0, 1, 1);
    return c;
}

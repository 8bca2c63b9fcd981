// reflect: /E main /T ps_3_0
// A ps_3_0 water surface: inputs declared with dcl (usage and index), the screen position, two samplers.
sampler2D NormalMap : register(s1);
sampler2D ReflectionMap;
float4 WaterColor = {0.1, 0.3, 0.4, 1};
float2 Scroll;

float4 main(float2 uv : TEXCOORD0, float4 eye : TEXCOORD3, float2 screen : VPOS) : COLOR
{
    float3 n = tex2D(NormalMap, uv + Scroll).xyz * 2 - 1;
    float4 r = tex2D(ReflectionMap, screen / 512 + n.xy * 0.05);
    return lerp(WaterColor, r, saturate(eye.w));
}

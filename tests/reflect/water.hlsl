// reflect: /E main /T ps_3_0
// A ps_3_0 water surface: inputs declared with dcl (usage and index), two samplers, one at a fixed register.
sampler2D NormalMap : register(s1);
sampler2D ReflectionMap;
float4 WaterColor = {0.1, 0.3, 0.4, 1};
float2 Scroll;

float4 main(float2 uv : TEXCOORD0, float4 eye : TEXCOORD3, float4 sky : COLOR1) : COLOR
{
    float3 n = tex2D(NormalMap, uv + Scroll).xyz * 2 - 1;
    float4 r = tex2D(ReflectionMap, eye.xy / eye.w + n.xy * 0.05) * sky;
    return lerp(WaterColor, r, saturate(eye.w));
}

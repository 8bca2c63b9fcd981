// flags: /T ps_2_0 /E main
// A FOG member of the vertex shader's output struct is ignored while the ps_2_0 shader does not read it
// (tests/golden/ps_input_fog.hlsl); reading it is X4502 at the member's semantic (ps_2_0 has no fog input).
struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float2 Tex : TEXCOORD0;
    float  Fog : FOG;
};
float4 main(VS_OUTPUT i) : COLOR { return i.Tex.xyxy * i.Fog; }

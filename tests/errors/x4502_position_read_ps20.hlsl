// flags: /T ps_2_0 /E main
// The vertex shader's output struct as the pixel shader's input: POSITION is ignored while unread (see
// tests/golden/ps_input_position.hlsl), and reading it below ps_3_0 is X4502 at the field's semantic.
struct VS_OUTPUT
{
    float4 Pos : POSITION;
    float2 Tex : TEXCOORD0;
};
float4 main(VS_OUTPUT i) : COLOR { return i.Pos * i.Tex.x; }

// reflect-bytecode: /E main /T ps_2_0 /Qstrip_reflect
// Bytecode without its constant table: reflected without constants, with a note.
sampler2D Base;
float4 Tint;

float4 main(float2 uv : TEXCOORD0, float4 c : COLOR0) : COLOR
{
    return tex2D(Base, uv) * c * Tint;
}

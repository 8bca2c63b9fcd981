// reflect-bytecode: /E VS /T vs_1_1
// The bytecode of a compiled vertex shader: its constant table and the declared inputs; the outputs are the
// o registers it writes.
float4x4 WorldViewProj;
float4 MaterialColor;
float3 LightDir;

void VS(float4 pos : POSITION, float3 n : NORMAL, float2 uv : TEXCOORD1,
        out float4 oPos : POSITION, out float4 oColor : COLOR0, out float2 oUv : TEXCOORD2)
{
    oPos = mul(pos, WorldViewProj);
    oColor = MaterialColor * saturate(dot(n, LightDir));
    oUv = uv;
}

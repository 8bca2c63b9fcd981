// reflect: /E main /T vs_3_0
// vs_3_0 declares its outputs: o# registers with usage and index.
float4x4 WorldViewProj;
float Time = 0;

void main(float4 pos : POSITION, float2 uv : TEXCOORD0,
          out float4 oPos : POSITION, out float2 oUv : TEXCOORD0, out float4 oEye : TEXCOORD3)
{
    oPos = mul(pos, WorldViewProj);
    oUv = uv + float2(Time, Time * 0.5);
    oEye = float4(pos.xyz, 1);
}

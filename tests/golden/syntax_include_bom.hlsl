// A file with a UTF-8 byte-order mark (Visual Studio writes one) that includes with backslashes
#include <shaders\lighting.fxh>
#include "shaders\\lighting.fxh"
cbuffer Light : register(b0)
{
    float3 LightDir;
    float3 LightColor;
};
float4 main(float3 n : TEXCOORD0) : COLOR { return float4(Lambert(normalize(n), LightDir, LightColor), 1); }

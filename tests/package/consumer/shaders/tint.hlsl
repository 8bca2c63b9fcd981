#include "a.fxh"
float4 tint;
float4 main(float2 uv : TEXCOORD0) : COLOR { return Scale(tint) * uv.x; }

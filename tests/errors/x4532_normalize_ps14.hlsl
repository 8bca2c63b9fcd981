// flags: /T ps_1_4 /E main
float4 main(float3 n : TEXCOORD0) : COLOR { return normalize(n).xyzz; }

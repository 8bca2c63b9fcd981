// flags: /T ps_2_0 /E main
float4 main(float3 n : TEXCOORD0) : COLOR { float4 c = n; return c; }

// flags: /T ps_2_0 /E main
float4 main(float3 x : TEXCOORD0) : COLOR { return (flaot4)x; }

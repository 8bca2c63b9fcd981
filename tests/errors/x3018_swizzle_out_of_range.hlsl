// flags: /T ps_2_0 /E main
float4 main(float2 c : TEXCOORD0) : COLOR { return c.z; }

// flags: /T ps_3_0 /E main
float4 main(float2 t[2][2] : TEXCOORD0, uniform float4 k[2][2]) : COLOR { return k[1][1]; }

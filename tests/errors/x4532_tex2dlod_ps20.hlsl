// flags: /T ps_2_0 /E main
sampler2D s;
float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2Dlod(s, float4(uv, 0, 1)); }

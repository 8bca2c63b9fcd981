// flags: /T ps_2_0 /E main
float4 main(float2 uv : TEXCOORD0) : COLOR { return tex2D(uv, uv); }

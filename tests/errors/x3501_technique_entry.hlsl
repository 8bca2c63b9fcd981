// flags: /T fx_2_0
float4 main() : COLOR { return 1; }
technique T { pass P { PixelShader = compile ps_2_0 Missing(); } }

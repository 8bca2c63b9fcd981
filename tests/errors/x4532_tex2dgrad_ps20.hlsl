// flags: /T ps_2_0 /E main
// texldd (tex2Dgrad, the 4-argument tex2D) needs gradient instructions: one error for each
sampler2D s;
float4 main(float4 t : TEXCOORD0) : COLOR { return tex2Dgrad(s, t.xy, t.zw, t.wz) +
                                                   tex2D(s, t.xy, t.zw, t.yx); }

// flags: /T ps_1_1 /E main
// ps_1_x has no texldb
sampler2D s;
float4 main(float4 t : TEXCOORD0) : COLOR { return tex2Dbias(s, t); }

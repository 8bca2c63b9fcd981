// flags: /T ps_1_4 /E main
// ps_1_x has no texldp: tex2Dproj is shader model 2 and up
sampler2D s;
float4 main(float4 t : TEXCOORD0) : COLOR { return tex2Dproj(s, t); }

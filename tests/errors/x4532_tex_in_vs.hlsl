// flags: /T vs_2_0 /E main
sampler2D s;
float4 main(float4 p : POSITION) : POSITION { return tex2D(s, p.xy); }

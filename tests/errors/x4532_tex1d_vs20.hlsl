// flags: /T vs_2_0 /E main
// vs_2_0 has no texture sampling at all
sampler1D s;
float4 main(float4 p : POSITION) : POSITION { return tex1Dlod(s, p); }

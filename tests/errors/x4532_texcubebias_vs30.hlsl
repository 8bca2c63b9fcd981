// flags: /T vs_3_0 /E main
// a vertex shader samples with texldl only: texCUBEbias (texldb) is not available
samplerCUBE s;
float4 main(float4 p : POSITION) : POSITION { return texCUBEbias(s, p); }

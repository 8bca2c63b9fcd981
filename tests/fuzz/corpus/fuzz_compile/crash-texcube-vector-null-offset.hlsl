samplerCUBE e;
float4 k;
float4 main() : COLOR { return texCUBE(e, k.xyz); }

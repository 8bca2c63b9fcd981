// flags: /T ps_3_0 /E main
float4 main() : COLOR { return dot(); }

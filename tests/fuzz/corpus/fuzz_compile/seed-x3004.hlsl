// flags: /T ps_2_0 /E main
float4 main() : COLOR { return x; }

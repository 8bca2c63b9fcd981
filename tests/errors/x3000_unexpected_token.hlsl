// flags: /T ps_2_0 /E main
float4 main() : COLOR { return float4(1, 2, 3, 4) + ; }

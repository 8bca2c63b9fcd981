// flags: /T ps_2_0 /E PS
float4 main() : COLOR { return 1; }

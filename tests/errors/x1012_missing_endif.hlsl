// flags: /T ps_2_0 /E main
#if 1
float4 main() : COLOR { return 1; }

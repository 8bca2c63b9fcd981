// flags: /T ps_2_0 /E main
float4 main() : COLOR { float a = 1; (a + 1) = 2; return a; }

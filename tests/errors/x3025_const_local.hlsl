// flags: /T ps_2_0 /E main
float4 main() : COLOR { const float a = 1; a = 2; return a; }

// flags: /T ps_2_0 /E main
float4 main() : COLOR { float a = 1; float a = 2; return a; }

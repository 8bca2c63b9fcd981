// flags: /T ps_2_0 /E main
float4 main() : COLOR { int a = 7; int b = 0; return a / b; }

// flags: /T ps_2_0 /E main
float4 main() : COLOR { float4 c = { 1, 2, 3 }; return c; }

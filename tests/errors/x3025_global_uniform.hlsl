// flags: /T ps_2_0 /E main
float4 tint;
float4 main() : COLOR { tint = 1; return tint; }

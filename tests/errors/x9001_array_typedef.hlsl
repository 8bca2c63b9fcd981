// flags: /T ps_2_0 /E main
typedef float4 Palette[4];
float4 main() : COLOR { return 0; }

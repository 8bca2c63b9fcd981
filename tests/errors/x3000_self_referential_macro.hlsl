// flags: /T ps_2_0 /E main
#define A B B
#define B A A
float4 main() : COLOR { return A; }

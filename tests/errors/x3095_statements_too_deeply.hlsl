// flags: /T ps_2_0 /E main
#define A {{{{{{{{
#define B A A A A A A A A
#define Z }}}}}}}}
#define Y Z Z Z Z Z Z Z Z
float4 main(float4 c : COLOR0) : COLOR { B B B B B Y Y Y Y Y return c; }

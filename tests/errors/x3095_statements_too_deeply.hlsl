// flags: /T ps_2_0 /E main
#define A {{{{{{{{
#define B A A A A A A A A
#define C B B B B B B B B B B B B B B B B B
#define Z }}}}}}}}
#define Y Z Z Z Z Z Z Z Z
#define X Y Y Y Y Y Y Y Y Y Y Y Y Y Y Y Y Y
float4 main(float4 c : COLOR0) : COLOR { C X return c; }

// flags: /T ps_2_0 /E main
#define A(x) ((((((((x))))))))
#define B(x) A(A(A(A(x))))
#define C(x) B(B(B(B(x))))
float4 main(float4 c : COLOR0) : COLOR { return C(C(C(c))); }

// flags: /T ps_2_0 /E main
struct S { float a; float a; };
float4 main() : COLOR { return 1; }

// flags: /T ps_2_0 /E main
float4 f(float a) { return a +; }
float4 g(float a) { return * a; }
float4 main() : COLOR { return 1; }

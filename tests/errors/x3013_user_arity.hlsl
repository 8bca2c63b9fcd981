// flags: /T ps_2_0 /E main
float f(float a, float b) { return a * b; }
float4 main() : COLOR { return f(1); }

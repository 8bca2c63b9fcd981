// flags: /T ps_2_0 /E main
#ifndef FOO
#error FOO must be defined
#endif
float4 main() : COLOR { return 1; }

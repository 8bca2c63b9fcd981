// flags: /T ps_2_0 /E main
float4 k;
float4 main() : COLOR { float a[k.x]; a[0] = 1; return a[0]; }

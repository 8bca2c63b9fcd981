// flags: /T vs_2_0 /E main
float4 main(float4 p : POSITION) : POSITION { return clamp(p, 0); }

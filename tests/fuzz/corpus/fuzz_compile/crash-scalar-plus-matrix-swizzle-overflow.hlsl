// flags: /T vs_2_0 /E main
float4x4 m;
float4 main(float p : POSITION) : POSITION { return (p + m)[0]; }

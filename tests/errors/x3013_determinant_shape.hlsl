// flags: /T vs_2_0 /E main
float2x3 m;
float4 main(float4 p : POSITION) : POSITION { return p * determinant(m); }

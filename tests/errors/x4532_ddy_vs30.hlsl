// flags: /T vs_3_0 /E main
// derivatives exist only in pixel shaders
float4 main(float4 p : POSITION) : POSITION { return p + ddy(p); }

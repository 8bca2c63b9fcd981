// flags: /T vs_3_0 /E main
float4 main(float4 p : POSITION) : POSITION { float s; sincos(p.x, s); return s; }

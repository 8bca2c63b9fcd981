// flags: /T vs_3_0 /E main
float4 main(float4 p : POSITION) : POSITION { clip(p.x); return p; }

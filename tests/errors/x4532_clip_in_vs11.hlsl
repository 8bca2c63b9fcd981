// flags: /T vs_1_1 /E main
float4 main(float4 p : POSITION) : POSITION { clip(p.xyz); return p; }

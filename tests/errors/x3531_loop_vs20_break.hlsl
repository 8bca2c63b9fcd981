// flags: /T vs_2_0 /E main
float4 main(float4 p : POSITION) : POSITION { float4 r = 0; [loop] for (int i = 0; i < 4; i++) { if (r.x > p.y) break; r += p; } return r; }

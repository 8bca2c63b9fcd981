// flags: /T vs_2_0 /E main
float4 K[4];
float4 main(float4 p : POSITION) : POSITION { float4 r = p; for (int i = 0; i < 5; i++) r += K[i]; return r; }

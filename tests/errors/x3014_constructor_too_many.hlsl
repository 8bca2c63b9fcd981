// flags: /T ps_2_0 /E main
float4 main() : COLOR { float2 a = float2(1, 2, 3); return a.xyxy; }

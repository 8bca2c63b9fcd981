// flags: /T ps_2_0 /E main
// vPos exists in ps_3_0 only
float4 main(float2 p : VPOS) : COLOR { return float4(p, 0, 1); }

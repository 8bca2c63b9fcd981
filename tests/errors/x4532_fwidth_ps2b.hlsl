// flags: /T ps_2_b /E main
// ps_2_b has no gradient instructions (dsx/dsy): fwidth is ddx and ddy
float4 main(float4 t : TEXCOORD0) : COLOR { return fwidth(t); }

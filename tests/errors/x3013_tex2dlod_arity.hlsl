// flags: /T ps_3_0 /E main
// the lod/proj/bias forms take (sampler, float4): no gradient overload
sampler2D s;
float4 main(float4 t : TEXCOORD0) : COLOR { return tex2Dlod(s, t, t.xy, t.xy); }

// flags: /T ps_3_0 /E main
// ddx of a value computed inside a dynamic branch is a gradient in divergent flow control, like tex2D there;
// tex2Dgrad (texldd: explicit gradients) in the same branch is fine
sampler2D s;
float4 k;
float4 main(float4 t : TEXCOORD0) : COLOR {
  float4 r = 0;
  [branch] if (t.x > k.x) { float2 c = t.xy * k.y; r = float4(ddx(c), 0, 0) + tex2Dgrad(s, c, k.zw, k.wz); }
  return r;
}

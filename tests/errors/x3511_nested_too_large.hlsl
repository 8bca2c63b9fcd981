// flags: /T ps_2_0 /E main
// 1024 x 1024 nested iterations: more instructions than the unrolling allows, X3511 at the outer loop (quickly)
float4 main(float4 c : COLOR0) : COLOR {
  float4 r = 0;
  for (int i = 0; i < 1024; i++)
    for (int j = 0; j < 1024; j++) r += c * j;
  return r;
}

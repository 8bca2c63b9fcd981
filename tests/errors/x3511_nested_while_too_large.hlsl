// flags: /T ps_2_0 /E main
// the same with while loops (unrolled by the front end): X3511 where the limit is passed
float4 main(float4 c : COLOR0) : COLOR {
  float4 r = 0;
  int i = 0;
  while (i < 1024) {
    int j = 0;
    while (j < 1024) { r += c * j; j++; }
    i++;
  }
  return r;
}

// 64 mad + the mov to oC0: 65 arithmetic slots, one more than ps_2_0 has (fits ps_2_a's 512).
float4 k;
float4 main(float4 c : COLOR0) : COLOR
{
    float4 r = c;
    for (int i = 0; i < 64; i++) r = r * k + c;
    return r;
}

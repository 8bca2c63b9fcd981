// flags: /T ps_2_0 /E main
float4 main(float4 c : COLOR0) : COLOR
{
    float4 r = c;
    for (int i = 0; i < 70; i++) r = r * c + float4(i, i + 1, i + 2, i + 3);
    return r;
}

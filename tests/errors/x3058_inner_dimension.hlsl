// flags: /T ps_2_0 /E main
float4 k;
float4 main() : COLOR
{
    float a[2][k.x] = { 1, 2, 3, 4 };
    return a[0][0];
}

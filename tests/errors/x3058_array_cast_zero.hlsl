// flags: /T ps_2_0 /E main
float4 main(float4 v : TEXCOORD0) : COLOR
{
    float a[1] = (float[0]) v;
    return a[0];
}

// flags: /T ps_3_0 /E main
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 r = 0;
    for (int i = 0; i < 3; i++)
    {
        switch (i) { case 1: continue; default: r += 1; }
    }
    return r;
}

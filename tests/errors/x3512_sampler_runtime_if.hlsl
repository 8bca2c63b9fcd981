// flags: /T ps_3_0 /E main
// A sampler assigned inside an if on a run-time value: the if cannot choose the sampler the tex2D after it reads.
sampler2D A;
sampler2D B;
float4 c;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    sampler2D s = A;
    if (c.x > 0)
        s = B;
    return tex2D(s, uv);
}

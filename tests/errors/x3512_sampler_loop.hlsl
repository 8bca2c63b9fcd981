// flags: /T ps_3_0 /E main
// A sampler assigned in a loop with a run-time count (kept as a loop at ps_3_0): after it, which sampler the
// variable holds depends on the count. X3512 at the use, and no X3511 from the unrolling tried first.
sampler2D A;
sampler2D B;
int n;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    sampler2D s = A;
    for (int i = 0; i < n; i++)
        s = B;
    return tex2D(s, uv);
}

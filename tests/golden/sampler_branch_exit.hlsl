// A sampler variable assigned inside a branch that returns: the branch samples the sampler it assigned (B), the
// code after the if only runs where the branch did not, with the sampler from before it (A). A branch that
// assigns a sampler and falls through is X3512 instead (tests/errors/x3512_sampler_runtime_if.hlsl).
sampler2D A;
sampler2D B;
float4 c;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    sampler2D s = A;
    if (c.x > 0)
    {
        s = B;
        return tex2D(s, uv);
    }
    return tex2D(s, uv) * 2;
}

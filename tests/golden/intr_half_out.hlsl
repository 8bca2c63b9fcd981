// half through the math intrinsics: every instruction of the expansions is _pp at ps_2_0, the ones writing
// out parameters (sincos, frexp) included, and the scalar log/exp under the half steps too.
float4 a;
float4 main() : COLOR
{
    half s, c;
    half h = a.x;
    sincos(h, s, c);
    half e;
    half m = frexp(h, e);
    return float4(s, c, m, e);
}

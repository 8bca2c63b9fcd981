// /Gfa (avoid flow control) at ps_3_0: the if on a bool uniform is flattened (the bool read as 0/1 from a float
// register), the loop over an int uniform still cannot be unrolled and stays `rep i#`, [branch] is still honoured.
bool UseTint;
int Taps;
float4 Tint;
float4 Offset;

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 acc = 0;
    for (int i = 0; i < Taps; i++)
        acc += Offset;
    if (UseTint)
        acc *= Tint;
    [branch] if (uv.x > 0.5)
        acc.w = uv.y;
    return acc;
}

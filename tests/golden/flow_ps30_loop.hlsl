// ps_3_0 full flow control: a loop with a run-time trip count from an int uniform (rep i#), a break on a computed
// condition (break_comp), and a texture read in a branch on an interpolated coordinate.
sampler2D Tex;
int Taps;
float4 Offset;

float4 main(float2 uv : TEXCOORD0, float2 uv2 : TEXCOORD1) : COLOR
{
    float4 sum = 0;
    float2 p = uv;
    [loop] for (int i = 0; i < Taps; i++)
    {
        sum += tex2D(Tex, p);
        p += Offset.xy;
        if (sum.a >= 4)
            break;
    }
    [branch] if (uv.y < 0.5)
        sum += tex2D(Tex, uv2);
    return sum / 4;
}

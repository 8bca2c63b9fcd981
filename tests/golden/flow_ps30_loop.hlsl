// ps_3_0 full flow control: a loop with a run-time trip count from an int uniform (rep i#), a break on a computed
// condition (break_comp), and a texture read in a branch on an interpolated coordinate (allowed in dynamic flow
// control: its gradients come from the interpolator).
sampler2D Tex;
int Steps;
float4 Step;

float4 main(float2 uv : TEXCOORD0, float2 uv2 : TEXCOORD1) : COLOR
{
    float4 sum = 0;
    [loop] for (int i = 0; i < Steps; i++)
    {
        sum += Step * uv.x;
        if (sum.a >= 4)
            break;
    }
    [branch] if (uv.y < 0.5)
        sum += tex2D(Tex, uv2);
    return sum / 4;
}

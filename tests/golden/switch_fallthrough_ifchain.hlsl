// tests/golden/switch_fallthrough.hlsl's switch written by hand as the if / else-if chain it lowers to: the same
// slot count.
float4 A;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 r = 0;
    int sel = (int)(uv.y * 4 + 0.5);
    for (int k = 0; k < 3; k++)
    {
        int s = sel + k;
        if (s == 0) { r += A; r += uv.x; }
        else if (s == 1) { r += uv.x; }
        else if (s == 2) { r *= 0.5; }
    }
    return r;
}

// A 13-tap horizontal Gaussian blur as post-processing shaders of 2004-2005 wrote it: the taps' coordinates are
// computed in the pixel shader from the interpolated one. Every read is first-order dependent (the coordinates
// depend on no texture read), so it fits ps_2_0 with a couple of temporaries (docs/isa-and-profiles.md
// "Dependent reads"); with a register-level taint it needed 13 and failed with X4560.
sampler2D Source;
float2 PixelSize;
static const int TAPS = 13;
static const float Kernel[TAPS] = { 0.0022, 0.0088, 0.0270, 0.0648, 0.1210, 0.1760, 0.1995,
                                    0.1760, 0.1210, 0.0648, 0.0270, 0.0088, 0.0022 };

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 sum = 0;
    for (int i = 0; i < TAPS; i++)
        sum += tex2D(Source, uv + float2((i - TAPS / 2) * PixelSize.x, 0)) * Kernel[i];
    return sum;
}

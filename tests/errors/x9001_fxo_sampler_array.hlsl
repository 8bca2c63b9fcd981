// flags: /T fx_2_0
// An array of samplers has no value layout hlslc writes yet (nor do shaders read sampler arrays): X9001 at it.
sampler2D Maps[2];
float4 PS(float2 uv : TEXCOORD0) : COLOR { return float4(uv, 0, 1); }
technique T
{
    pass P0
    {
        PixelShader = compile ps_2_0 PS();
    }
}

// flags: /T fx_2_0
// A state expression with an operator the FXLC expression code hlslc writes has no form for: X9001 at it.
int Ref;
float4 PS() : COLOR { return 1; }
technique T
{
    pass P0
    {
        AlphaRef = Ref % 3;
        PixelShader = compile ps_2_0 PS();
    }
}

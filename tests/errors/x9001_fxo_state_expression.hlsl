// flags: /T fx_2_0
// A state set from a parameter needs preshader code (FXLC), which hlslc does not write: X9001 at the value.
float Ref;
float4 PS() : COLOR { return Ref; }
technique T
{
    pass P0
    {
        AlphaRef = Ref;
        PixelShader = compile ps_2_0 PS();
    }
}

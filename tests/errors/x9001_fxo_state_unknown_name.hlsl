// flags: /T fx_2_0
// A state expression over a name that is neither a numeric parameter nor a value name of the state: X9001.
static const float Half = 0.5;
float4 PS() : COLOR { return 1; }
technique T
{
    pass P0
    {
        FogStart = Half * 4;
        PixelShader = compile ps_2_0 PS();
    }
}

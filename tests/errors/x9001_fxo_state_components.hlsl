// flags: /T fx_2_0
// A state value with more components than the state takes (FogStart is one float): X9001 at the value.
float4 Tint;
float4 PS() : COLOR { return Tint; }
technique T
{
    pass P0
    {
        FogStart = Tint * 2;
        PixelShader = compile ps_2_0 PS();
    }
}

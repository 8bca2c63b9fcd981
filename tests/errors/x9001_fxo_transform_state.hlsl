// flags: /T fx_2_0
// An effect binary cannot carry a matrix state yet: X9001 at the state, and no .fxo.
float4 PS() : COLOR { return 1; }
technique T
{
    pass P0
    {
        WorldTransform[0] = float4x4(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1);
        PixelShader = compile ps_2_0 PS();
    }
}

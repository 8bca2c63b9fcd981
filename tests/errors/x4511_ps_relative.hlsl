// flags: /T ps_2_0 /E main
// A uniform array read at a run-time index in a pixel shader: pixel shaders cannot address constants relatively.
float4 Palette[4];

float4 main(float2 uv : TEXCOORD0) : COLOR
{
    int i = (int)(uv.x * 4);
    return Palette[i];
}

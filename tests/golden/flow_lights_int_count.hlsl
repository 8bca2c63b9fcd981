// A light loop over an int uniform count indexing a uniform array (issue 7).
// Vertex shaders: `loop aL, i#` on NumLights' own i# (D3DX sets it to (n, 0, 1, 0)) with c[aL + base] reads,
// as fxc. ps_3_0 cannot address c# relatively (aL indexes only v# in pixel shaders): the array size (8) bounds
// the loop, which is unrolled and flattened.
int NumLights;
float4 LightColor[8];

float4 PSMain(float3 n : TEXCOORD0) : COLOR
{
    float4 c = 0;
    for (int i = 0; i < NumLights; i++) c += LightColor[i] * n.x;
    return c;
}

float4 VSMain(float3 n : TEXCOORD0) : POSITION
{
    float4 c = 0;
    for (int i = 0; i < NumLights; i++) c += LightColor[i] * n.x;
    return c;
}

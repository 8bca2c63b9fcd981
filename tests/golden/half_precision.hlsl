// half arithmetic is computed at partial precision (_pp) in pixel shaders; float stays full precision
float4 main(half3 n : TEXCOORD0, float3 l : TEXCOORD1) : COLOR
{
    half3 nn = normalize(n);
    float d = saturate(dot(nn, l));
    half4 c = d * half4(1, 0.5, 0.25, 1);
    return c;
}

// flags: /T ps_2_0 /E main
// a constructor is not an l-value (fxc's l-values include flat casts, not constructors: docs/language.md)
float4 main(float4 v : TEXCOORD0) : COLOR
{
    float a = 0, b = 0;
    float2(a, b) = v.xy;
    return float4(a, b, 0, 1);
}

// Struct uniforms (issue 8): each member starts a register; the constant table has the members (class struct,
// type void, Columns = the number of values), the listing prints them as fxc does
struct Light
{
    float3 Dir;
    float4 Color;
    row_major float3x3 Basis;
    float Range[2];
};
Light Sun;
Light Lamps[2];
float4 main(float3 n : TEXCOORD0) : COLOR
{
    float3 l = mul(Sun.Basis, Sun.Dir);
    return saturate(dot(n, l)) * Sun.Color * Sun.Range[1] + Lamps[1].Color * Lamps[0].Range[0];
}

// two-dimensional arrays as shader inputs and outputs (issue 8): float2 t[2][2] : TEXCOORD1 takes TEXCOORD1..4,
// row by row (t[0][0], t[0][1], t[1][0], t[1][1]), as a struct member and as a parameter
struct VOut { float4 p : POSITION; float2 t[2][2] : TEXCOORD1; };
VOut VS(float4 p : POSITION, float2 uv : TEXCOORD0)
{
    VOut o;
    o.p = p;
    o.t[0][0] = uv;
    o.t[0][1] = uv * 2;
    o.t[1][0] = uv.yx;
    o.t[1][1] = -uv;
    return o;
}
float4 PS(float2 t[2][2] : TEXCOORD1) : COLOR
{
    return float4(t[0][1] + t[1][1], t[1][0].x, t[0][0].y);
}

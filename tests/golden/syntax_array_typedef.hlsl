// array typedefs (issue 8): a uniform of an array typedef, an array of one (Quad q2[2] is float4 q2[2][4]),
// a typedef of a typedef, a parameter and a local of an array typedef
typedef float4 Quad[4];
typedef float3 Tri[3];
typedef Tri TriPair[2];
Quad q;
Quad q2[2];
float sumTri(Tri t) { return t[0].x + t[1].y + t[2].z; }
float4 main(float3 n : TEXCOORD0) : COLOR
{
    Tri t = { n, n * 2, n * 3 };
    TriPair p;
    p[0] = t;
    p[1][2] = n.zyx;
    return float4(sumTri(t), q[2].y + q2[1][3].w, p[0][1].z + p[1][2].y, 1);
}

// Declarations a 2004 shader writes (issue 8): templates, pack_matrix, matrices of every size, storage classes,
// a multi-dimensional uniform array, a cbuffer; the constant table lists them in the listing's header.
#pragma pack_matrix(row_major)
float3x4 Bones;                       // row_major by the pragma: 3 registers
#pragma pack_matrix(column_major)
matrix<float, 3, 3> Rot;              // float3x3, column_major: 3 registers
vector<float, 3> Offset;
row_major float2x3 RowM;
column_major float4x2 ColM;
float1x1 One;
static const float Scale = 0.5;
extern uniform float4 Tint;
shared float4 Fog;
volatile float Blend;
float4 Grid[2][3];
cbuffer Extra { half4 Bias; double Gain; };
float4 main(float4 p : POSITION, float2 uv : TEXCOORD0) : POSITION
{
    float3 w = mul(Bones, p);
    w = mul(w, Rot) + Offset;
    float2 r = mul(RowM, w) + mul(ColM, uv) + One._m00;
    return float4(w * Scale, r.x) * Tint + Fog * Blend + Grid[1][2] + Bias * Gain;
}

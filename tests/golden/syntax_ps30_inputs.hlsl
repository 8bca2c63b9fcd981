// ps_3_0 inputs: VPOS and VFACE are vPos and vFace (no v# register), _centroid and _pp in any case are dcl
// modifiers, an array input takes one semantic per element (TEXCOORD1..TEXCOORD3)
float4 main(float2 pos : VPOS, float face : VFACE, float4 c : color0_centroid, half4 d : TexCoord0_pp,
            float2 t[3] : TEXCOORD1) : COLOR
{
    float4 r = c * d + float4(t[0] + t[1], t[2]);
    r.xy += pos * 0.01;
    return face > 0 ? r : -r;
}

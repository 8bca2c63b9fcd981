// sin and cos where the profile has the sincos instruction: the range reduction mad/frc/mad, then sincos (at
// vs_2_0/ps_2_0 with the D3DSINCOSCONST1/2 constant registers, at SM3 one source); vs_1_1 expands the macro.
// The half call computes in _pp at ps_2_0.
float4 Angle;
float4 main(float4 t : TEXCOORD0) : COLOR
{
    half h = Angle.y;
    return float4(sin(t.x * Angle.x), cos(h), sin(Angle.z), cos(Angle.z));
}

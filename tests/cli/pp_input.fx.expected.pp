#line 4 "tests/cli/pp_input.fx"
float4 twoLights;



float4 main(float4 c : COLOR0) : COLOR { return ((c) * 0.5); }

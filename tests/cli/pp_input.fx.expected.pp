#line 4
float4 twoLights;



float4 main(float4 c : COLOR0) : COLOR { return ((c) * 0.5); }

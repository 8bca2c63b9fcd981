float4x4 wvp;
float4 VS(float4 p : POSITION) : POSITION { return mul(p, wvp); }

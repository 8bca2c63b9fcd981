// /P test input: macros, conditionals and an include.
#define SCALE(x) ((x) * 0.5)
#if LIGHTS > 1
float4 twoLights;
#else
float4 oneLight;
#endif
float4 main(float4 c : COLOR0) : COLOR { return SCALE(c); }

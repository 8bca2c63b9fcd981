// included as <shaders\lighting.fxh> and "shaders\\lighting.fxh" (Windows paths)
#ifndef LIGHTING_FXH
#define LIGHTING_FXH
float3 Lambert(float3 n, float3 l, float3 c) { return saturate(dot(n, l)) * c; }
#endif

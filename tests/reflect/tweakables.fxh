// reflect: (no options, no technique: the parameters only)
// A shared include of tweakables, reflected on its own: parameters without shaders.
shared float Time : TIME <string UIWidget = "none";>;
float2 Tiling <
    string UIName = "Tiling";
    float2 UIMin = {0.5, 0.5};
    float2 UIMax = {8, 8};
> = {2, 2};
float3x3 ColorMatrix = {1, 0, 0,  0, 1, 0,  0, 0, 1};
float Weights[3] = {0.25, 0.5, 0.25};
half4 Tint : COLOR = float4(1, 0.5, 0.25, 1);
string Technique = "Main";

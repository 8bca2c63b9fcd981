// reflect: (no options: the effect; docs/reflection.md shows this output)
float4 Tint : DIFFUSE <string UIName = "Tint"; string UIWidget = "color";> = {1, 0.5, 0.25, 1};
texture BaseMap;
sampler2D Base = sampler_state { Texture = <BaseMap>; MinFilter = Linear; };
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(Base, uv) * Tint; }
technique Tinted { pass P0 { AlphaBlendEnable = false; PixelShader = compile ps_2_0 PS(); } }

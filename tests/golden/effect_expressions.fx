// The effect binary's golden listing for the states hlslc writes beyond literal render states: transforms and
// shader constants with literal values, Sampler[n] naming a sampler, NULL shaders, states that name a parameter
// (<Ref>) and states computed from parameters (FXLC expression code d3dx9 evaluates when the pass is applied).
float4x4 World : WORLD;
float Ref = 0.25;
float Scale = 2;
float4 FogTint = {0.5, 0.25, 0.125, 1};
int FogPacked = 0x00FF8040;
bool DepthOn = true;
int Aniso = 4;
texture DiffuseMap;
sampler2D Diffuse = sampler_state
{
    Texture = <DiffuseMap>;
    MinFilter = Anisotropic;
    MaxAnisotropy = Aniso * 2;
};

float4 VS(float4 pos : POSITION) : POSITION { return mul(pos, World); }
float4 PS(float2 uv : TEXCOORD0) : COLOR { return tex2D(Diffuse, uv) * FogTint; }

technique Literals
{
    pass Transforms
    {
        WorldTransform[1] = float4x4(1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 0, 4, 5, 6, 1);
        ViewTransform = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -10, 1};
        TextureTransform[2] = float4x4(0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1, 0, 0.5, 0.5, 0, 1);
        VertexShaderConstantF[4] = float4(1, 2, 3, 4);
        VertexShaderConstantF[8] = float4x4(1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1);
        VertexShaderConstant4[12] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1};
        PixelShaderConstant1[3] = float4(0.25, 0.5, 0.75, 1);
        PixelShaderConstantB[2] = true;
        PixelShaderConstantI[0] = int4(3, 0, 1, 0);
        Sampler[0] = <Diffuse>;
        Sampler[1] = Diffuse;
        VertexShader = NULL;
        PixelShader = compile ps_2_0 PS();
    }
}

technique Computed
{
    pass FromParameters
    {
        ZEnable = DepthOn;
        AlphaRef = Ref * 255;
        FogColor = FogPacked;
        FogDensity = <Ref>;
        FogStart = Scale * 10 + 1;
        FogEnd = Scale > 1 ? 100 : 50;
        SrcBlend = DepthOn ? SrcAlpha : One;
        LightDiffuse[0] = FogTint * 0.5;
        LightAmbient[0] = float4(Scale, 0, FogTint.y, 1 - Ref);
        WorldTransform[0] = World;
        VertexShaderConstantF[0] = FogTint.zyx / Scale;
        VertexShader = compile vs_2_0 VS();
        PixelShader = NULL;
    }
}

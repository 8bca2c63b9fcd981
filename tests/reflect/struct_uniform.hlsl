// reflect-bytecode: /E main /T ps_2_0
// A struct uniform in the constant table: class struct, type void, Columns 3 + 4 + 4 = 11 values, its members
// with their own type infos; L in c0-c2 (Dir, Color, Scale), Ls[2] in c3-c8.
struct Light { float3 Dir; float4 Color; float4 Scale; };
Light L;
Light Ls[2];
float4 main() : COLOR { return L.Color * L.Dir.x + Ls[1].Scale; }

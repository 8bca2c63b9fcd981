// reflect:
// Multi-dimensional arrays count every element: Grid 2 x 3 = 6, the member Weights 2 x 2 = 4
float4 Grid[2][3];
struct Skin { float Weights[2][2]; float4 Tint; };
Skin Character;

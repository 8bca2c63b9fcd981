// switch (flattened as fxc lowers it on SM2/3): fallthrough from case 1 into case 2, a default
int Mode;
float4 main(float4 c : COLOR0) : COLOR
{
    float4 r = 0;
    switch (Mode)
    {
    case 0: r = c; break;
    case 1: r.x = 1;
    case 2: r += c * 2; break;
    default: r = 1; break;
    }
    return r;
}

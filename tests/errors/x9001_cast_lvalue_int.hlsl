// flags: /T ps_2_0 /E main
// a cast from an int variable to float as an l-value would store a float into the int: not supported
float4 main() : COLOR
{
    int2 k = 0;
    ((float2)k).y = 2.5;
    return k.y;
}

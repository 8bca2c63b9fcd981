// a switch whose first section falls through into the second (issue 8), in a loop: fxc flattens a switch into a
// chain of compares, and hlslc makes it an if / else-if chain whose case-0 branch holds a copy of case 1's
// statements (compiler/parse/switch_lower.cpp). Its twin switch_fallthrough_ifchain.hlsl is that chain written
// by hand: the two listings must have the same slot count. Before, this was a loop that ran once with a flag
// per section: 66 arithmetic slots, past ps_2_0's 64 (X5608), and 65 ps_3_0 slots.
float4 A;
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 r = 0;
    int sel = (int)(uv.y * 4 + 0.5);
    for (int k = 0; k < 3; k++)
    {
        switch (sel + k)
        {
        case 0: r += A;
        case 1: r += uv.x; break;
        case 2: r *= 0.5; break;
        }
    }
    return r;
}

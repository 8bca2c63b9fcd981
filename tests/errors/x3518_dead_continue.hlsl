// flags: /T ps_2_0 /E main
// a continue outside any loop is an error where it is written, even in code that never runs (fxc checks it when
// it reads the statement; the lowering skips the branch)
float4 main() : COLOR
{
    float4 c = 1;
    if (false)
        continue;
    return c;
}

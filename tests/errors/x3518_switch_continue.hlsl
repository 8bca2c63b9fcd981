// flags: /T ps_2_0 /E main
// a continue in a switch that is in no loop: the switch is not a loop (X3518 at the continue)
int k;
float4 main() : COLOR
{
    float4 r = 0;
    switch (k) { case 1: continue; default: r += 1; }
    return r;
}

// flags: /T ps_2_0 /E main
// 1,040 run-time breaks in one loop body: each guards the rest of the body one level deeper; past 1024 levels
// the front end stops with X3095 (before, 20,000 of them overflowed the stack: SIGSEGV)
#define S1 if (c.x > 0.5) break; r += c;
#define S4 S1 S1 S1 S1
#define S16 S4 S4 S4 S4
#define S64 S16 S16 S16 S16
#define S256 S64 S64 S64 S64
float4 main(float4 c : TEXCOORD0) : COLOR
{
    float4 r = 0;
    for (int k = 0; k < 2; k++)
    {
        S256 S256 S256 S256
        S16
    }
    return r;
}

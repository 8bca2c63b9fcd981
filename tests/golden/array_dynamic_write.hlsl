// A palette of four colours edited at run time: the pixel's column picks the entry that is overwritten, its row
// the entry whose green is replaced. ps_2_0 cannot index registers, so each write becomes one select per entry
// (the entry a run-time index names: s_j - s_j+1 with s_j = index >= j - 0.5, shared with the reads).
float4 main(float2 uv : TEXCOORD0) : COLOR
{
    float4 pal[4];
    for (int k = 0; k < 4; k++) pal[k] = k;
    int i = uv.x * 4 + 0.5;
    int j = uv.y * 4 + 0.5;
    pal[i] = -1;
    pal[j].y = 9;
    return float4(pal[0].x, pal[1].y, pal[i].z + pal[j].y, pal[3].w);
}

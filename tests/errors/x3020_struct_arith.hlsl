// flags: /T vs_2_0 /E main
struct O { float4 p : POSITION; };
O main(float4 p : POSITION) { O o = (O)0; o.p = o + p; return o; }

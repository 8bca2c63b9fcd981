// flags: /T vs_2_0 /E main
struct O { float4 p : POSITION; };
O main(float4 p : POSITION) { O o; o.q = p; return o; }

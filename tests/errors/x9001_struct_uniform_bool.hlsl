// flags: /T ps_2_0 /E main
struct Mat { float4 diffuse; bool lit; };
Mat M;
float4 main() : COLOR { return M.diffuse; }

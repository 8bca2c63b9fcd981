// reflect-bytecode: /E main /T ps_3_0
// A struct uniform with int, bool and struct members (issue 8): each member starts a register (tint c0, count c1,
// on c2, inner.uv c3, inner.w c4: 5 registers); Columns counts values (4 + 1 + 1 + 3 = 9, the nested struct 3);
// count is class scalar type int, on scalar bool, inner class struct type void with its own two members.
struct Inner { float2 uv; float w; };
struct Mat { float4 tint; int count; bool on; Inner inner; };
Mat m;
float4 main() : COLOR { return m.on ? m.tint * m.count + m.inner.w + float4(m.inner.uv, 0, 0) : 0; }

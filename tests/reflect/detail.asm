; reflect-bytecode: (assembled with hlslc asm)
; ps_1_1 declares nothing: the inputs are the t# registers sampled and the v# colours read, the output is r0.
ps_1_1
tex t0
tex t1
mul r0, t0, v0
mul r0.rgb, r0, t1
add r0.a, r0.a, v1.a

; reflect-bytecode: (assembled with hlslc asm)
; ps_3_0 with the screen position and the face register: vPos is VPOS, vFace is VFACE, v# carry their dcl usage.
ps_3_0
def c0, 1, 0, 0, 1
def c1, 0, 0, 1, 1
dcl_color1 v3.xyz
dcl vPos.xy
dcl vFace
mul r0.xy, vPos, c0.x
cmp r1, vFace, c0, c1
mad r1.xyz, r1, v3, r0.xyxx
mov oC0, r1
mov oDepth, r0.x

vs_2_x @s_0
    def c0, 1setp, 0, 0,sßL2_0ßL2_0
    def_d4 t0
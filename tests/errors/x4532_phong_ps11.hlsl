// flags: /T ps_1_1 /E PS /I ../../samples
#include "../../samples/phong.fx"

// flags: /T ps_2_0 /E main
#include "does_not_exist.h"
float4 main() : COLOR { return 1; }

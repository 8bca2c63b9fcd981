// Building IR by hand in the unit tests: one instruction appended per call (test_flowgen.cpp, test_ir_verify.cpp).
#pragma once

#include <utility>
#include <vector>

#include "compiler/ir/ir.h"

namespace hlslc::test {

inline ir::ValueId Append(ir::Function& f, ir::Op op, int width, std::vector<ir::ValueId> args = {}, int param = 0,
                          int param2 = 0) {
  ir::Inst in;
  in.op = op;
  in.width = uint8_t(width);
  in.args = std::move(args);
  in.param = param;
  in.param2 = param2;
  f.insts.push_back(in);
  return ir::ValueId(f.insts.size() - 1);
}

}  // namespace hlslc::test

// Per-profile target decisions for the front end and the passes (pass.h: Target).
#include "compiler/opt/pass.h"

namespace hlslc::opt {

namespace {
// Code generation emits D3D9 flow control (if/else/endif, rep/loop, break_comp, LoopIndex as aL, constant-element
// Load/Store as temps). false until compiler/codegen implements it; then profiles with flow control keep it.
constexpr bool kCodegenFlowControl = true;
}  // namespace

Target TargetFor(const profiles::Profile& profile) {
  Target t;
  t.keepFlowControl = kCodegenFlowControl && profile.flow > 0;
  t.dynamicFlow = profile.flow >= 2;
  t.predication = profile.predication;
  t.staticDepth = profile.staticFlowDepth;
  t.dynamicDepth = profile.dynamicFlowDepth;
  return t;
}

}  // namespace hlslc::opt

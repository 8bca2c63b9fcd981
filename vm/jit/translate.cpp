// Program -> LLVM IR (translate.h). Every rule below mirrors vm/exec/machine.cpp; where a line of the
// interpreter matters for the bits of a result, the comment quotes it.
#include "vm/jit/translate.h"

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Intrinsics.h>
#include <llvm/IR/Module.h>

#include <cfloat>
#include <cstddef>
#include <limits>
#include <map>
#include <set>

namespace hlslc::vm::jit {

namespace {

namespace L = llvm;
using isa::Opcode;
using V4 = std::array<L::Value*, 4>;

constexpr int kMaxCallDepth = 16;     // the interpreter's call stack
constexpr int kMaxTranslated = 20000;  // instructions after inlining calls (beyond: left to the interpreter)

bool IsRegisterFile(File f) {
  return f != File::Const && f != File::ConstInt && f != File::ConstBool && f != File::Sampler && f != File::Label;
}

class Tx {
 public:
  // w: the lanes of the vectors (the batch's, or a divisor of it: then the function loops over chunks of w lanes)
  Tx(const Program& p, const Layout& lay, L::Module& m, int w, const FragmentLayout* frag)
      : p_(p), lay_(lay), W_(w), chunks_(lay.lanes / w), frag_(frag), mod_(m), c_(m.getContext()), B(c_), EB(c_) {
    f32 = L::Type::getFloatTy(c_);
    i1 = L::Type::getInt1Ty(c_);
    i8 = L::Type::getInt8Ty(c_);
    i32 = L::Type::getInt32Ty(c_);
    i64 = L::Type::getInt64Ty(c_);
    iL = L::IntegerType::get(c_, unsigned(w));
    ptr = L::PointerType::get(c_, 0);
    vf = L::FixedVectorType::get(f32, unsigned(w));
    vm = L::FixedVectorType::get(i1, unsigned(w));
    vi = L::FixedVectorType::get(i32, unsigned(w));
    vi64 = L::FixedVectorType::get(i64, unsigned(w));
  }

  bool Run(const std::string& name, std::string& why);

 private:
  struct Frame {
    Opcode kind;
    L::AllocaInst *saved, *cond, *broken, *count, *step, *savedLoop;
    L::BasicBlock* head;
    int instance;
  };

  // ---- values ----
  L::Constant* C(float x) { return L::ConstantFP::get(vf, double(x)); }
  L::Constant* AllTrue() { return L::Constant::getAllOnesValue(vm); }
  L::Constant* AllFalse() { return L::Constant::getNullValue(vm); }
  L::Value* Any(L::Value* mask) { return B.CreateICmpNE(B.CreateBitCast(mask, iL), L::ConstantInt::get(iL, 0)); }
  L::Value* Sel(L::Value* c, L::Value* a, L::Value* b) { return B.CreateSelect(c, a, b); }
  L::Value* Abs(L::Value* x) { return B.CreateUnaryIntrinsic(L::Intrinsic::fabs, x); }
  L::Value* Floor(L::Value* x) { return B.CreateUnaryIntrinsic(L::Intrinsic::floor, x); }
  L::Value* RoundEven(L::Value* x) { return B.CreateUnaryIntrinsic(L::Intrinsic::roundeven, x); }
  L::AllocaInst* Slot(L::Type* t, const char* n) { return EB.CreateAlloca(t, nullptr, n); }
  L::Value* Ld(L::AllocaInst* a) { return B.CreateLoad(a->getAllocatedType(), a); }
  void St(L::AllocaInst* a, L::Value* v) { B.CreateStore(v, a); }
  L::BasicBlock* NewBlock(const char* n) { return L::BasicBlock::Create(c_, n, fn_); }
  L::Value* Compare(uint8_t c, L::Value* a, L::Value* b) {
    switch (c) {
      case 1: return B.CreateFCmpOGT(a, b);
      case 2: return B.CreateFCmpOEQ(a, b);
      case 3: return B.CreateFCmpOGE(a, b);
      case 4: return B.CreateFCmpOLT(a, b);
      case 5: return B.CreateFCmpUNE(a, b);
      case 6: return B.CreateFCmpOLE(a, b);
      default: return AllFalse();
    }
  }
  // `x != 0` (true for NaN)
  L::Value* NonZero(L::Value* x) { return B.CreateFCmpUNE(x, C(0)); }

  // ---- registers ----
  L::Value* RegPtr(File f, int index, int c) {
    int64_t at = lay_.base[size_t(f)] + int64_t(index) * lay_.regStride + int64_t(c) * lay_.compStride;
    return B.CreateConstGEP1_64(f32, regs_, uint64_t(at));
  }
  bool Cached(File f, int index) const { return cache_.count({int(f), index}) != 0; }
  L::Value* Read(File f, int index, int c) {
    auto it = cache_.find({int(f), index});
    if (it != cache_.end()) return Ld(it->second[size_t(c)]);
    return B.CreateAlignedLoad(vf, RegPtr(f, index, c), L::Align(4));
  }
  void Store(File f, int index, int c, L::Value* v) {
    auto it = cache_.find({int(f), index});
    if (it != cache_.end()) {
      St(it->second[size_t(c)], v);
      return;
    }
    B.CreateAlignedStore(v, RegPtr(f, index, c), L::Align(4));
  }

  // AddressIndex: `v > -1e6f && v < 1e6f ? int(v) : (1 << 24)`
  L::Value* AddressIndex(L::Value* a) {
    L::Value* in = B.CreateAnd(B.CreateFCmpOGT(a, C(-1e6f)), B.CreateFCmpOLT(a, C(1e6f)));
    L::Value* t = B.CreateFPToSI(Sel(in, a, C(0)), vi);
    return Sel(in, t, L::ConstantInt::get(vi, 1 << 24));
  }
  L::Value* LaneIota() {
    std::vector<L::Constant*> l;
    for (int i = 0; i < W_; ++i) l.push_back(L::ConstantInt::get(i64, uint64_t(i)));
    return L::ConstantVector::get(l);
  }

  V4 Uniform(File f, int index);
  V4 GatherConst(const XSrc& s);
  V4 GatherReg(const XSrc& s);
  V4 Fetch(const XSrc& s);
  void WriteComp(const XDst& d, int c, L::Value* x, L::Value* mask);
  void WriteDst(const XInst& in, const V4& d, L::Value* wm);

  // ---- helpers ----
  L::FunctionCallee Helper(const char* name, std::vector<L::Type*> args) {
    return mod_.getOrInsertFunction(name, L::FunctionType::get(L::Type::getVoidTy(c_), args, false));
  }
  L::Value* SpillPtr(L::AllocaInst* buf, int c) { return B.CreateConstGEP1_64(f32, buf, uint64_t(c * W_)); }
  void Spill(L::AllocaInst* buf, const V4& v) {
    for (int c = 0; c < 4; ++c) B.CreateAlignedStore(v[size_t(c)], SpillPtr(buf, c), L::Align(4));
  }
  V4 Unspill(L::AllocaInst* buf) {
    V4 v;
    for (int c = 0; c < 4; ++c) v[size_t(c)] = B.CreateAlignedLoad(vf, SpillPtr(buf, c), L::Align(4));
    return v;
  }
  L::Value* CallUnary(const char* name, L::Value* x) {
    B.CreateAlignedStore(x, SpillPtr(spillA_, 0), L::Align(4));
    B.CreateCall(Helper(name, {ptr, ptr, i32}), {spillA_, spillOut_, L::ConstantInt::get(i32, uint64_t(W_))});
    return B.CreateAlignedLoad(vf, SpillPtr(spillOut_, 0), L::Align(4));
  }
  L::Value* CallPow(L::Value* a, L::Value* b) {
    B.CreateAlignedStore(a, SpillPtr(spillA_, 0), L::Align(4));
    B.CreateAlignedStore(b, SpillPtr(spillB_, 0), L::Align(4));
    B.CreateCall(Helper("hlslc_jit_pow", {ptr, ptr, ptr, i32}), {spillA_, spillB_, spillOut_, L::ConstantInt::get(i32, uint64_t(W_))});
    return B.CreateAlignedLoad(vf, SpillPtr(spillOut_, 0), L::Align(4));
  }

  // ---- flow ----
  L::Value* BrokenMask() {
    for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
      if (it->kind == Opcode::Loop || it->kind == Opcode::Rep) return Ld(it->broken);
    return AllFalse();
  }
  Frame* LoopFrame() {
    for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
      if (it->kind == Opcode::Loop || it->kind == Opcode::Rep) return &*it;
    return nullptr;
  }
  void Exit(int status) {
    statusPhi_->addIncoming(L::ConstantInt::get(i32, uint64_t(status)), B.GetInsertBlock());
    B.CreateBr(exit_);
  }
  bool Fail(std::string why) {
    if (why_.empty()) why_ = std::move(why);
    return false;
  }
  bool Body(int start, int depth, bool main);
  bool Instruction(const XInst& in, int depth, std::map<int, L::BasicBlock*>& landing, int instance, size_t base, bool main,
                   bool& stop);
  bool Collect();
  L::BasicBlock* finish_ = nullptr;
  bool Arithmetic(const XInst& in, V4& d, bool& write);

  const Program& p_;
  const Layout& lay_;
  const int W_, chunks_;
  const FragmentLayout* frag_;
  // the fused fragment function's batch (FragmentBatch's fields, loaded at entry)
  L::Value *fN_ = nullptr, *fSlot_ = nullptr, *fPlanes_ = nullptr, *fDx_ = nullptr, *fDy_ = nullptr, *fZ_ = nullptr,
           *fQi_ = nullptr, *fLive_ = nullptr, *fDepth_ = nullptr, *fColor_ = nullptr, *fPixels_ = nullptr;
  void LoadFragmentBatch(L::Value* fb);
  void Interpolation(L::Value* chunk);
  void FragmentOutput(L::Value* chunk);
  L::Value* I64(int64_t v) { return L::ConstantInt::get(i64, uint64_t(v)); }
  L::Value* Concat(std::vector<L::Value*> parts);
  L::Module& mod_;
  L::LLVMContext& c_;
  L::IRBuilder<> B, EB;
  L::Type *f32, *i1, *i8, *i32, *i64, *iL, *ptr;
  L::FixedVectorType *vf, *vm, *vi, *vi64;
  L::Function* fn_ = nullptr;
  L::Value *ctx_ = nullptr, *regs_ = nullptr, *cf_ = nullptr, *nf_ = nullptr, *ci_ = nullptr, *ni_ = nullptr, *cb_ = nullptr,
           *nb_ = nullptr, *stepLimit_ = nullptr;
  L::AllocaInst *m_ = nullptr, *steps_ = nullptr, *killed_ = nullptr, *spillA_ = nullptr, *spillB_ = nullptr,
                *spillC_ = nullptr, *spillOut_ = nullptr;
  std::array<L::AllocaInst*, 4> d_{};
  std::map<std::pair<int, int>, std::array<L::AllocaInst*, 4>> cache_;
  std::set<std::pair<int, int>> written_;
  std::array<bool, kFiles> memFile_{};
  std::map<std::pair<int, int>, V4> uniform_;
  L::BasicBlock* exit_ = nullptr;
  L::PHINode* statusPhi_ = nullptr;
  std::vector<Frame> frames_;
  int instances_ = 0, translated_ = 0;
  std::string why_;
};

// A constant read without relative addressing: the same for every lane, loaded once at entry.
// `idx >= 0 && idx < size ? constants[idx] : 0` (Fetch); i# converted to float, b# as 1 or 0.
V4 Tx::Uniform(File f, int index) {
  auto key = std::make_pair(int(f), index);
  auto it = uniform_.find(key);
  if (it != uniform_.end()) return it->second;
  L::IRBuilder<>& b = EB;
  V4 v;
  auto splat = [&](L::Value* s) { return b.CreateVectorSplat(unsigned(W_), s); };
  if (f == File::ConstBool) {
    L::Value* ok = b.CreateICmpSLT(L::ConstantInt::get(i64, uint64_t(index)), nb_);
    auto* t1 = L::FixedVectorType::get(i8, 1);
    L::Value* at = b.CreateGEP(i8, cb_, L::ConstantInt::get(i64, uint64_t(index)));
    L::Value* x = b.CreateMaskedLoad(t1, at, L::Align(1), b.CreateVectorSplat(1, ok), L::Constant::getNullValue(t1));
    L::Value* one = b.CreateICmpNE(b.CreateExtractElement(x, uint64_t(0)), L::ConstantInt::get(i8, 0));
    L::Value* s = b.CreateSelect(one, L::ConstantFP::get(f32, 1.0), L::ConstantFP::get(f32, 0.0));
    for (auto& c : v) c = splat(s);
  } else {
    bool isInt = f == File::ConstInt;
    L::Type* et = isInt ? i32 : f32;
    auto* t4 = L::FixedVectorType::get(et, 4);
    L::Value* ok = b.CreateICmpSLT(L::ConstantInt::get(i64, uint64_t(index)), isInt ? ni_ : nf_);
    L::Value* at = b.CreateGEP(et, isInt ? ci_ : cf_, L::ConstantInt::get(i64, uint64_t(index) * 4));
    L::Value* x = b.CreateMaskedLoad(t4, at, L::Align(4), b.CreateVectorSplat(4, ok), L::Constant::getNullValue(t4));
    for (int c = 0; c < 4; ++c) {
      L::Value* s = b.CreateExtractElement(x, uint64_t(c));
      if (isInt) s = b.CreateSIToFP(s, f32);
      v[size_t(c)] = splat(s);
    }
  }
  uniform_[key] = v;
  return v;
}

// c#[a0.x + n] and the like: per lane, out of range reads 0.
V4 Tx::GatherConst(const XSrc& s) {
  L::Value* idx = B.CreateAdd(AddressIndex(Read(s.relFile, 0, s.relComp)), L::ConstantInt::get(vi, s.index));
  L::Value* wide = B.CreateSExt(idx, vi64);
  L::Value* n = B.CreateVectorSplat(unsigned(W_), s.file == File::Const ? nf_ : s.file == File::ConstInt ? ni_ : nb_);
  L::Value* ok = B.CreateAnd(B.CreateICmpSGE(wide, L::ConstantInt::get(vi64, 0)), B.CreateICmpSLT(wide, n));
  L::Value* safe = Sel(ok, wide, L::ConstantInt::get(vi64, 0));
  V4 v;
  if (s.file == File::ConstBool) {
    auto* v8 = L::FixedVectorType::get(i8, unsigned(W_));
    L::Value* x = B.CreateMaskedGather(v8, B.CreateGEP(i8, cb_, safe), L::Align(1), ok, L::Constant::getNullValue(v8));
    L::Value* s1 = Sel(B.CreateICmpNE(x, L::ConstantInt::get(v8, 0)), C(1), C(0));
    for (auto& c : v) c = s1;
    return v;
  }
  bool isInt = s.file == File::ConstInt;
  L::Value* four = B.CreateMul(safe, L::ConstantInt::get(vi64, 4));
  for (int c = 0; c < 4; ++c) {
    L::Value* at = B.CreateAdd(four, L::ConstantInt::get(vi64, uint64_t(c)));
    if (isInt) {
      L::Value* x = B.CreateMaskedGather(vi, B.CreateGEP(i32, ci_, at), L::Align(4), ok, L::Constant::getNullValue(vi));
      v[size_t(c)] = B.CreateSIToFP(x, vf);
    } else {
      v[size_t(c)] = B.CreateMaskedGather(vf, B.CreateGEP(f32, cf_, at), L::Align(4), ok, C(0));
    }
  }
  return v;
}

// r#[aL + n], o#[a0.x + n]: `(idx >= 0 && idx < size) ? R(file, idx)[c][lane] : 0`; the file lives in memory.
V4 Tx::GatherReg(const XSrc& s) {
  L::Value* idx = B.CreateAdd(AddressIndex(Read(s.relFile, 0, s.relComp)), L::ConstantInt::get(vi, s.index));
  L::Value* wide = B.CreateSExt(idx, vi64);
  L::Value* ok = B.CreateAnd(B.CreateICmpSGE(wide, L::ConstantInt::get(vi64, 0)),
                             B.CreateICmpSLT(wide, L::ConstantInt::get(vi64, uint64_t(lay_.size[size_t(s.file)]))));
  L::Value* safe = Sel(ok, wide, L::ConstantInt::get(vi64, 0));
  L::Value* rows = B.CreateAdd(B.CreateMul(safe, L::ConstantInt::get(vi64, uint64_t(lay_.regStride))), LaneIota());
  V4 v;
  for (int c = 0; c < 4; ++c) {
    L::Value* at = B.CreateAdd(rows, L::ConstantInt::get(vi64, uint64_t(lay_.base[size_t(s.file)] + c * lay_.compStride)));
    v[size_t(c)] = B.CreateMaskedGather(vf, B.CreateGEP(f32, regs_, at), L::Align(4), ok, C(0));
  }
  return v;
}

V4 Tx::Fetch(const XSrc& s) {
  V4 raw;
  bool cfile = !IsRegisterFile(s.file);
  if (cfile && !s.relative) raw = Uniform(s.file, s.index);
  else if (cfile) raw = GatherConst(s);
  else if (s.relative) raw = GatherReg(s);
  else
    for (int c = 0; c < 4; ++c) raw[size_t(c)] = Read(s.file, s.index, c);
  V4 v;
  for (int c = 0; c < 4; ++c) v[size_t(c)] = raw[s.swz[size_t(c)]];
  using isa::SrcMod;
  for (auto& x : v) {
    switch (s.mod) {
      case SrcMod::None: case SrcMod::Dz: case SrcMod::Dw: break;
      case SrcMod::Neg: x = B.CreateFNeg(x); break;
      case SrcMod::Bias: x = B.CreateFSub(x, C(0.5f)); break;                  // x - 0.5f
      case SrcMod::BiasNeg: x = B.CreateFNeg(B.CreateFSub(x, C(0.5f))); break;  // -(x - 0.5f)
      case SrcMod::Sign: x = B.CreateFSub(B.CreateFMul(C(2), x), C(1)); break;  // 2 * x - 1
      case SrcMod::SignNeg: x = B.CreateFNeg(B.CreateFSub(B.CreateFMul(C(2), x), C(1))); break;
      case SrcMod::Comp: x = B.CreateFSub(C(1), x); break;    // 1 - x
      case SrcMod::X2: x = B.CreateFMul(C(2), x); break;      // 2 * x
      case SrcMod::X2Neg: x = B.CreateFMul(C(-2), x); break;  // -2 * x
      case SrcMod::Abs: x = Abs(x); break;
      case SrcMod::AbsNeg: x = B.CreateFNeg(Abs(x)); break;
      case SrcMod::Not: x = Sel(NonZero(x), C(0), C(1)); break;  // x != 0 ? 0.f : 1.f
    }
  }
  if (s.mod == SrcMod::Dz || s.mod == SrcMod::Dw) {
    L::Value* w = v[s.mod == SrcMod::Dz ? 2 : 3];
    for (int c = 0; c < 2; ++c) v[size_t(c)] = Sel(NonZero(w), B.CreateFDiv(v[size_t(c)], w), C(0));  // w != 0 ? v / w : 0
  }
  return v;
}

// Write/WriteLanes: shift, _sat (NaN saturates to 0), then the lanes of the mask.
void Tx::WriteComp(const XDst& d, int c, L::Value* x, L::Value* mask) {
  if (d.shift) {
    float scale = d.shift >= 0 ? float(1 << d.shift) : 1.f / float(1 << -d.shift);
    x = B.CreateFMul(x, C(scale));  // x *= scale
  }
  if (d.sat) x = Sel(B.CreateFCmpOGT(x, C(1)), C(1), Sel(B.CreateFCmpOGT(x, C(0)), x, C(0)));
  if (mask != AllTrue()) x = Sel(mask, x, Read(d.file, d.index, c));
  Store(d.file, d.index, c, x);
  if (Cached(d.file, d.index)) written_.insert({int(d.file), d.index});
}

void Tx::WriteDst(const XInst& in, const V4& d, L::Value* wm) {
  if (in.predicated) {
    V4 pv = Fetch(in.pred);
    for (int c = 0; c < 4; ++c)
      if (in.dst.mask & (1 << c)) WriteComp(in.dst, c, d[size_t(c)], B.CreateAnd(wm, NonZero(pv[size_t(c)])));
    return;
  }
  for (int c = 0; c < 4; ++c)
    if (in.dst.mask & (1 << c)) WriteComp(in.dst, c, d[size_t(c)], wm);
}

// The non-flow instructions: d (the interpreter's `V d`, which keeps what an instruction does not set) from the
// sources. false: not translated.
bool Tx::Arithmetic(const XInst& in, V4& d, bool& write) {
  auto S = [&](int k) { return Fetch(in.src[size_t(k)]); };
  auto each = [&](auto fn) {
    for (int c = 0; c < 4; ++c) d[size_t(c)] = fn(c);
  };
  switch (in.op) {
    case Opcode::Nop: case Opcode::Label: write = false; return true;
    case Opcode::Mov:
      d = S(0);
      if (in.dst.file == File::Addr) each([&](int c) { return RoundEven(d[size_t(c)]); });  // nearbyint
      return true;
    case Opcode::Add: { V4 a = S(0), b = S(1); each([&](int c) { return B.CreateFAdd(a[c], b[c]); }); return true; }
    case Opcode::Sub: { V4 a = S(0), b = S(1); each([&](int c) { return B.CreateFSub(a[c], b[c]); }); return true; }
    case Opcode::Mul: { V4 a = S(0), b = S(1); each([&](int c) { return B.CreateFMul(a[c], b[c]); }); return true; }
    case Opcode::Mad: {
      V4 a = S(0), b = S(1), e = S(2);
      each([&](int c) { return B.CreateFAdd(B.CreateFMul(a[c], b[c]), e[c]); });
      return true;
    }
    case Opcode::Min: { V4 a = S(0), b = S(1); each([&](int c) { return Sel(B.CreateFCmpOLT(a[c], b[c]), a[c], b[c]); }); return true; }
    case Opcode::Max: { V4 a = S(0), b = S(1); each([&](int c) { return Sel(B.CreateFCmpOGE(a[c], b[c]), a[c], b[c]); }); return true; }
    case Opcode::Slt: { V4 a = S(0), b = S(1); each([&](int c) { return Sel(B.CreateFCmpOLT(a[c], b[c]), C(1), C(0)); }); return true; }
    case Opcode::Sge: { V4 a = S(0), b = S(1); each([&](int c) { return Sel(B.CreateFCmpOGE(a[c], b[c]), C(1), C(0)); }); return true; }
    case Opcode::Cmp: {
      V4 a = S(0), b = S(1), e = S(2);
      each([&](int c) { return Sel(B.CreateFCmpOGE(a[c], C(0)), b[c], e[c]); });
      return true;
    }
    case Opcode::Cnd: {
      V4 a = S(0), b = S(1), e = S(2);
      each([&](int c) { return Sel(B.CreateFCmpOGT(a[c], C(0.5f)), b[c], e[c]); });
      return true;
    }
    case Opcode::Lrp: {  // a * (b - e) + e
      V4 a = S(0), b = S(1), e = S(2);
      each([&](int c) { return B.CreateFAdd(B.CreateFMul(a[c], B.CreateFSub(b[c], e[c])), e[c]); });
      return true;
    }
    case Opcode::Frc: {  // r = x - floor(x); r >= 1 ? nextafter(1, 0) : r
      V4 a = S(0);
      each([&](int c) {
        L::Value* r = B.CreateFSub(a[c], Floor(a[c]));
        return Sel(B.CreateFCmpOGE(r, C(1)), C(0x1.fffffep-1f), r);
      });
      return true;
    }
    case Opcode::Abs: { V4 a = S(0); each([&](int c) { return Abs(a[c]); }); return true; }
    case Opcode::Sgn: {
      V4 a = S(0);
      each([&](int c) { return Sel(B.CreateFCmpOGT(a[c], C(0)), C(1), Sel(B.CreateFCmpOLT(a[c], C(0)), C(-1), C(0))); });
      return true;
    }
    case Opcode::Rcp: case Opcode::Rsq: case Opcode::Exp: case Opcode::Log: case Opcode::Expp: case Opcode::Logp: {
      const XSrc& s = in.src[0];
      bool replicate = s.swz[0] == s.swz[1] && s.swz[1] == s.swz[2] && s.swz[2] == s.swz[3];
      V4 a = S(0);
      L::Value* x = a[replicate ? 0 : 3];
      bool vs1 = !p_.version.IsPixel() && p_.version.major == 1;
      L::Value* r;
      switch (in.op) {
        case Opcode::Rcp:  // f == 0 ? FLT_MAX : (f == 1 ? 1 : 1 / f)
          r = Sel(B.CreateFCmpOEQ(x, C(0)), C(FLT_MAX), Sel(B.CreateFCmpOEQ(x, C(1)), C(1), B.CreateFDiv(C(1), x)));
          break;
        case Opcode::Rsq: {  // |f|: f == 0 ? FLT_MAX : (f == 1 ? 1 : 1 / sqrt(f))
          L::Value* f = Abs(x);
          L::Value* q = B.CreateFDiv(C(1), B.CreateUnaryIntrinsic(L::Intrinsic::sqrt, f));
          r = Sel(B.CreateFCmpOEQ(f, C(0)), C(FLT_MAX), Sel(B.CreateFCmpOEQ(f, C(1)), C(1), q));
          break;
        }
        case Opcode::Exp: case Opcode::Expp: r = CallUnary("hlslc_jit_exp2", x); break;
        default: {  // |f|: f == 0 ? -FLT_MAX : log2(f)
          L::Value* f = Abs(x);
          r = Sel(B.CreateFCmpOEQ(f, C(0)), C(-FLT_MAX), CallUnary("hlslc_jit_log2", f));
          break;
        }
      }
      each([&](int) { return r; });
      if (in.op == Opcode::Expp && vs1) {
        L::Value* fl = Floor(x);
        d[0] = CallUnary("hlslc_jit_exp2", fl);
        d[1] = B.CreateFSub(x, fl);
        d[2] = r;
        d[3] = C(1);
      }
      return true;
    }
    case Opcode::Pow: {  // pow(|a.x|, b.x)
      V4 a = S(0), b = S(1);
      L::Value* r = CallPow(Abs(a[0]), b[0]);
      each([&](int) { return r; });
      return true;
    }
    case Opcode::Dp3: case Opcode::Dp4: {  // s = 0; s += a * b, in component order
      V4 a = S(0), b = S(1);
      L::Value* s = C(0);
      for (int c = 0; c < (in.op == Opcode::Dp3 ? 3 : 4); ++c) s = B.CreateFAdd(s, B.CreateFMul(a[size_t(c)], b[size_t(c)]));
      each([&](int) { return s; });
      return true;
    }
    case Opcode::Dp2add: {
      V4 a = S(0), b = S(1), e = S(2);
      L::Value* s = B.CreateFAdd(B.CreateFAdd(B.CreateFMul(a[0], b[0]), B.CreateFMul(a[1], b[1])), e[0]);
      each([&](int) { return s; });
      return true;
    }
    case Opcode::M4x4: case Opcode::M4x3: case Opcode::M3x4: case Opcode::M3x3: case Opcode::M3x2: {
      int n = (in.op == Opcode::M4x4 || in.op == Opcode::M4x3) ? 4 : 3;
      int rows = (in.op == Opcode::M4x4 || in.op == Opcode::M3x4) ? 4 : (in.op == Opcode::M3x2 ? 2 : 3);
      V4 a = S(0);
      for (int r = 0; r < rows; ++r) {
        XSrc row = in.src[1];
        row.index = uint16_t(row.index + r);
        V4 b = Fetch(row);
        L::Value* s = C(0);
        for (int c = 0; c < n; ++c) s = B.CreateFAdd(s, B.CreateFMul(a[size_t(c)], b[size_t(c)]));  // s += a * b
        d[size_t(r)] = s;
      }
      return true;
    }
    case Opcode::Nrm: {
      V4 a = S(0);
      L::Value* f = B.CreateFAdd(B.CreateFAdd(B.CreateFMul(a[0], a[0]), B.CreateFMul(a[1], a[1])), B.CreateFMul(a[2], a[2]));
      L::Value* s = B.CreateFDiv(C(1), B.CreateUnaryIntrinsic(L::Intrinsic::sqrt, f));
      for (int c = 0; c < 4; ++c) St(d_[size_t(c)], B.CreateFMul(a[size_t(c)], s));
      // f == 0 || !(f >= FLT_MIN) || isinf(f): the interpreter's scaled path, for the whole batch
      L::Value* slow = B.CreateOr(B.CreateNot(B.CreateFCmpOGE(f, C(FLT_MIN))), B.CreateFCmpOEQ(Abs(f), C(std::numeric_limits<float>::infinity())));
      L::BasicBlock* slowBB = NewBlock("nrm.slow");
      L::BasicBlock* join = NewBlock("nrm.join");
      B.CreateCondBr(Any(slow), slowBB, join);
      B.SetInsertPoint(slowBB);
      Spill(spillA_, a);
      B.CreateCall(Helper("hlslc_jit_nrm", {ptr, ptr, i32}), {spillA_, spillOut_, L::ConstantInt::get(i32, uint64_t(W_))});
      V4 r = Unspill(spillOut_);
      for (int c = 0; c < 4; ++c) St(d_[size_t(c)], r[size_t(c)]);
      B.CreateBr(join);
      B.SetInsertPoint(join);
      for (int c = 0; c < 4; ++c) d[size_t(c)] = Ld(d_[size_t(c)]);
      return true;
    }
    case Opcode::Crs: {
      V4 a = S(0), b = S(1);
      auto x = [&](int i, int j) { return B.CreateFSub(B.CreateFMul(a[size_t(i)], b[size_t(j)]), B.CreateFMul(a[size_t(j)], b[size_t(i)])); };
      d[0] = x(1, 2);
      d[1] = x(2, 0);
      d[2] = x(0, 1);
      d[3] = C(0);
      return true;
    }
    case Opcode::Lit: {
      V4 a = S(0);
      L::Value *nl = a[0], *nh = a[1];
      L::Value* pw = B.CreateMaxNum(C(-127.9961f), B.CreateMinNum(C(127.9961f), a[3]));  // fmax(-127.9961f, fmin(127.9961f, w))
      L::Value* pos = B.CreateAnd(B.CreateFCmpOGT(nl, C(0)), B.CreateFCmpOGT(nh, C(0)));
      d[0] = C(1);
      d[1] = Sel(B.CreateFCmpOGT(nl, C(0)), nl, C(0));
      d[2] = Sel(pos, CallPow(nh, pw), C(0));
      d[3] = C(1);
      return true;
    }
    case Opcode::Dst: {
      V4 a = S(0), b = S(1);
      d[0] = C(1);
      d[1] = B.CreateFMul(a[1], b[1]);
      d[2] = a[2];
      d[3] = b[3];
      return true;
    }
    case Opcode::Sincos: {
      V4 a = S(0);
      d[0] = CallUnary("hlslc_jit_cos", a[0]);
      d[1] = CallUnary("hlslc_jit_sin", a[0]);
      d[2] = d[3] = C(0);
      return true;
    }
    case Opcode::Mova: { V4 a = S(0); each([&](int c) { return RoundEven(a[c]); }); return true; }
    case Opcode::Dsx: case Opcode::Dsy: {  // per quad: a[q + 1] - a[q] (x), a[q + 2] - a[q] (y)
      V4 a = S(0);
      std::vector<int> other, base;
      for (int l = 0; l < W_; ++l) {
        other.push_back((l & ~3) + (in.op == Opcode::Dsx ? 1 : 2));
        base.push_back(l & ~3);
      }
      each([&](int c) { return B.CreateFSub(B.CreateShuffleVector(a[c], other), B.CreateShuffleVector(a[c], base)); });
      return true;
    }
    case Opcode::Texkill: {  // lanes of m with a masked component < 0 (components x..w; ps_1_x never gets here)
      write = false;
      L::Value* k = AllFalse();
      for (int c = 0; c < 4; ++c)
        if (in.dst.mask & (1 << c)) k = B.CreateOr(k, B.CreateFCmpOLT(Read(in.dst.file, in.dst.index, c), C(0)));
      St(killed_, B.CreateOr(Ld(killed_), B.CreateAnd(k, Ld(m_))));
      return true;
    }
    case Opcode::Tex: case Opcode::Texldl: case Opcode::Texldd: {
      V4 coord = S(0);
      int sampler = in.src[1].index;
      int mode = in.op == Opcode::Texldl ? 3 : in.control;
      Spill(spillA_, coord);
      L::Value *dx = L::ConstantPointerNull::get(L::PointerType::get(c_, 0)), *dy = dx;
      if (in.op == Opcode::Texldd) {
        Spill(spillB_, S(2));
        Spill(spillC_, S(3));
        dx = spillB_, dy = spillC_, mode = 4;
      }
      B.CreateCall(Helper("hlslc_jit_sample", {ptr, ptr, i32, ptr, i32, ptr, ptr}),
                   {ctx_, spillA_, L::ConstantInt::get(i32, uint64_t(sampler)), spillOut_, L::ConstantInt::get(i32, uint64_t(mode)), dx, dy});
      d = Unspill(spillOut_);
      return true;
    }
    case Opcode::Setp: {
      V4 a = S(0), b = S(1);
      each([&](int c) { return Sel(Compare(in.control, a[c], b[c]), C(1), C(0)); });
      return true;
    }
    default: return Fail(std::string("the instruction '") + isa::FindOp(uint16_t(in.op))->mnemonic + "'");
  }
}

// One instruction, with the interpreter's flow control: its pc jumps become branches (an if whose mask is
// empty jumps to its else/endif, a rep/loop that does not run skips past its end), its frames become
// translation-time frames over allocas, and every executed instruction adds one step.
bool Tx::Instruction(const XInst& in, int depth, std::map<int, L::BasicBlock*>& landing, int instance, size_t base,
                     bool main, bool& stop) {
  if (++translated_ > kMaxTranslated) return Fail("the program is too long after inlining its calls");
  auto landingFor = [&](int pc) {
    L::BasicBlock*& b = landing[pc];
    if (!b) b = NewBlock("land");
    return b;
  };
  auto top = [&](bool loop) -> Frame* {
    if (frames_.size() <= base || frames_.back().instance != instance) return nullptr;
    Frame& f = frames_.back();
    bool isLoop = f.kind == Opcode::Loop || f.kind == Opcode::Rep;
    return isLoop == loop ? &f : nullptr;
  };
  auto S = [&](int k) { return Fetch(in.src[size_t(k)]); };
  St(steps_, B.CreateAdd(Ld(steps_), L::ConstantInt::get(i64, 1)));
  L::Value* wm = Ld(m_);
  switch (in.op) {
    case Opcode::If: case Opcode::Ifc: {
      L::Value* cond = in.op == Opcode::If ? NonZero(S(0)[0]) : [&] {
        V4 a = S(0), b = S(1);
        return Compare(in.control, a[0], b[0]);
      }();
      Frame f{Opcode::If, Slot(vm, "saved"), Slot(vm, "cond"), nullptr, nullptr, nullptr, nullptr, nullptr, instance};
      St(f.saved, wm);
      St(f.cond, cond);
      L::Value* m = B.CreateAnd(wm, cond);
      St(m_, m);
      frames_.push_back(f);
      L::BasicBlock* body = NewBlock("if");
      B.CreateCondBr(Any(m), body, landingFor(in.target));
      B.SetInsertPoint(body);
      return true;
    }
    case Opcode::Else: {
      Frame* f = top(false);
      if (!f) return Fail("an else that closes a caller's block");
      L::Value* m = B.CreateAnd(B.CreateAnd(Ld(f->saved), B.CreateNot(Ld(f->cond))), B.CreateNot(BrokenMask()));
      St(m_, m);
      L::BasicBlock* body = NewBlock("else");
      B.CreateCondBr(Any(m), body, landingFor(in.target));
      B.SetInsertPoint(body);
      return true;
    }
    case Opcode::Endif: {
      Frame* f = top(false);
      if (!f) return Fail("an endif that closes a caller's block");
      L::Value* saved = Ld(f->saved);
      frames_.pop_back();
      St(m_, B.CreateAnd(saved, B.CreateNot(BrokenMask())));
      return true;
    }
    case Opcode::Rep: case Opcode::Loop: {
      bool loop = in.op == Opcode::Loop;
      uint64_t ici = in.src[loop ? 1 : 0].index;
      auto* t4 = L::FixedVectorType::get(i32, 4);
      L::Value* ok = B.CreateICmpSLT(L::ConstantInt::get(i64, ici), ni_);
      L::Value* ic = B.CreateMaskedLoad(t4, B.CreateGEP(i32, ci_, L::ConstantInt::get(i64, ici * 4)), L::Align(4),
                                        B.CreateVectorSplat(4, ok), L::Constant::getNullValue(t4));
      L::Value* count = B.CreateExtractElement(ic, uint64_t(0));  // clamp(i.x, 0, 255)
      count = B.CreateBinaryIntrinsic(L::Intrinsic::smin, B.CreateBinaryIntrinsic(L::Intrinsic::smax, count, L::ConstantInt::get(i32, 0)),
                                      L::ConstantInt::get(i32, 255));
      Frame f{in.op, Slot(vm, "saved"), nullptr, Slot(vm, "broken"), Slot(i32, "count"), Slot(i32, "step"),
              loop ? Slot(f32, "savedLoop") : nullptr, nullptr, instance};
      St(f.saved, wm);
      St(f.broken, AllFalse());
      St(f.count, count);
      St(f.step, B.CreateExtractElement(ic, uint64_t(2)));
      if (loop) {  // aL = i.y in every lane and component; the old aL.x of lane 0 comes back at the end
        St(f.savedLoop, B.CreateExtractElement(Read(File::Loop, 0, 0), uint64_t(0)));
        L::Value* start = B.CreateVectorSplat(unsigned(W_), B.CreateSIToFP(B.CreateExtractElement(ic, uint64_t(1)), f32));
        for (int c = 0; c < 4; ++c) Store(File::Loop, 0, c, start);
        written_.insert({int(File::Loop), 0});
      }
      L::Value* skip = B.CreateOr(B.CreateICmpEQ(count, L::ConstantInt::get(i32, 0)), B.CreateNot(Any(wm)));
      L::BasicBlock* head = NewBlock("loop");
      L::BasicBlock* skipBB = NewBlock("loop.skip");
      B.CreateCondBr(skip, skipBB, head);
      B.SetInsertPoint(skipBB);
      St(m_, wm);
      B.CreateBr(landingFor(in.target + 1));
      B.SetInsertPoint(head);
      f.head = head;
      frames_.push_back(f);
      return true;
    }
    case Opcode::Endrep: case Opcode::Endloop: {
      Frame* fp = top(true);
      if (!fp) return Fail("an endloop that closes a caller's block");
      Frame f = *fp;
      L::Value* count = B.CreateSub(Ld(f.count), L::ConstantInt::get(i32, 1));
      St(f.count, count);
      L::Value* broken = Ld(f.broken);
      L::Value* cont = B.CreateAnd(B.CreateICmpSGT(count, L::ConstantInt::get(i32, 0)), Any(B.CreateAnd(wm, B.CreateNot(broken))));
      L::BasicBlock* again = NewBlock("loop.again");
      L::BasicBlock* done = NewBlock("loop.done");
      B.CreateCondBr(cont, again, done);
      B.SetInsertPoint(again);
      if (f.kind == Opcode::Loop) {
        L::Value* step = B.CreateVectorSplat(unsigned(W_), B.CreateSIToFP(Ld(f.step), f32));
        for (int c = 0; c < 4; ++c) Store(File::Loop, 0, c, B.CreateFAdd(Read(File::Loop, 0, c), step));
      }
      St(m_, B.CreateAnd(Ld(f.saved), B.CreateNot(broken)));
      L::BasicBlock* limit = NewBlock("loop.limit");
      B.CreateCondBr(B.CreateICmpUGT(Ld(steps_), stepLimit_), limit, f.head);
      B.SetInsertPoint(limit);
      Exit(int(ExecStatus::StepLimit));
      B.SetInsertPoint(done);
      if (f.kind == Opcode::Loop) {
        L::Value* back = B.CreateVectorSplat(unsigned(W_), Ld(f.savedLoop));
        for (int c = 0; c < 4; ++c) Store(File::Loop, 0, c, back);
      }
      L::Value* saved = Ld(f.saved);
      frames_.pop_back();
      St(m_, B.CreateAnd(saved, B.CreateNot(BrokenMask())));
      return true;
    }
    case Opcode::Break: case Opcode::Breakc: case Opcode::Breakp: {
      L::Value* cond = AllTrue();
      if (in.op == Opcode::Breakc) {
        V4 a = S(0), b = S(1);
        cond = Compare(in.control, a[0], b[0]);
      } else if (in.op == Opcode::Breakp) {
        cond = NonZero(S(0)[0]);
      }
      Frame* lf = LoopFrame();
      if (!lf) return Fail("break outside a loop");
      St(lf->broken, B.CreateOr(Ld(lf->broken), B.CreateAnd(wm, cond)));
      St(m_, B.CreateAnd(wm, B.CreateNot(cond)));
      return true;
    }
    case Opcode::Call: case Opcode::Callnz: {
      L::Value* go = L::ConstantInt::getTrue(c_);
      if (in.op == Opcode::Callnz) go = B.CreateFCmpUNE(B.CreateExtractElement(S(1)[0], uint64_t(0)), L::ConstantFP::get(f32, 0.0));
      L::BasicBlock* call = NewBlock("call");
      L::BasicBlock* after = NewBlock("call.after");
      B.CreateCondBr(go, call, after);
      B.SetInsertPoint(call);
      if (depth >= kMaxCallDepth) {
        Exit(int(ExecStatus::CallDepth));
      } else {
        if (!Body(in.target + 1, depth + 1, false)) return false;
        B.CreateBr(after);
      }
      B.SetInsertPoint(after);
      return true;
    }
    case Opcode::Ret:
      if (!main) {
        if (frames_.size() != base) return Fail("a ret inside flow control in a subroutine");
        stop = true;
        return true;
      }
      B.CreateBr(finish_);
      if (frames_.size() == base) {
        stop = true;
        return true;
      }
      B.SetInsertPoint(NewBlock("after.ret"));
      return true;
    default: {
      V4 d;
      for (int c = 0; c < 4; ++c) d[size_t(c)] = Ld(d_[size_t(c)]);
      bool write = true;
      if (!Arithmetic(in, d, write)) return false;
      for (int c = 0; c < 4; ++c) St(d_[size_t(c)], d[size_t(c)]);
      if (write) WriteDst(in, d, wm);
      return true;
    }
  }
}

bool Tx::Body(int start, int depth, bool main) {
  std::map<int, L::BasicBlock*> landing;
  int instance = ++instances_;
  size_t base = frames_.size();
  const int n = int(p_.code.size());
  auto land = [&](int pc) {
    auto it = landing.find(pc);
    if (it == landing.end()) return;
    if (!B.GetInsertBlock()->getTerminator()) B.CreateBr(it->second);
    B.SetInsertPoint(it->second);
    landing.erase(it);
  };
  for (int pc = start; pc < n; ++pc) {
    land(pc);
    bool stop = false;
    if (!Instruction(p_.code[size_t(pc)], depth, landing, instance, base, main, stop)) return false;
    if (stop) return landing.empty() || Fail("flow control the JIT does not follow");
  }
  land(n);
  if (!landing.empty() || frames_.size() != base) return Fail("flow control the JIT does not follow");
  if (!main) return Fail("a subroutine that runs past the end of the program");
  B.CreateBr(finish_);
  return true;
}

// Which registers the program names (kept in allocas between entry and exit) and which files it addresses
// relatively (kept in memory).
bool Tx::Collect() {
  for (const XInst& x : p_.code) {
    for (int k = 0; k < x.nsrc; ++k)
      if (x.src[size_t(k)].relative && IsRegisterFile(x.src[size_t(k)].file)) memFile_[size_t(x.src[size_t(k)].file)] = true;
    if (x.predicated && x.pred.relative) memFile_[size_t(x.pred.file)] = true;
  }
  bool ok = true;
  auto add = [&](File f, int i) {
    if (!IsRegisterFile(f) || memFile_[size_t(f)]) return;
    if (i < 0 || i >= lay_.size[size_t(f)]) {
      ok = false;
      return;
    }
    cache_.try_emplace({int(f), i}, std::array<L::AllocaInst*, 4>{});
  };
  for (const XInst& x : p_.code) {
    add(x.dst.file, x.dst.index);
    int rows = 1;
    if (x.op == Opcode::M4x4 || x.op == Opcode::M3x4) rows = 4;
    if (x.op == Opcode::M4x3 || x.op == Opcode::M3x3) rows = 3;
    if (x.op == Opcode::M3x2) rows = 2;
    for (int k = 0; k < x.nsrc; ++k) {
      const XSrc& s = x.src[size_t(k)];
      if (s.relative) add(s.relFile, 0);
      else
        for (int r = 0; r < (k == 1 ? rows : 1); ++r) add(s.file, s.index + r);
    }
    if (x.predicated) {
      if (x.pred.relative) add(x.pred.relFile, 0);
      else add(x.pred.file, x.pred.index);
    }
    if (x.op == Opcode::Loop) add(File::Loop, 0);
  }
  return ok || Fail("a register beyond its file");
}

bool Tx::Run(const std::string& name, std::string& why) {
  auto done = [&](bool ok) {
    if (!ok) why = why_.empty() ? "not translated" : why_;
    return ok;
  };
  if (!Collect()) return done(false);
  fn_ = L::Function::Create(L::FunctionType::get(i32, {ptr}, false), L::Function::ExternalLinkage, name, mod_);
  fn_->addParamAttr(0, L::Attribute::NoAlias);
  ctx_ = fn_->getArg(0);
  // entry: the context; head: one chunk of W_ lanes (the whole batch when chunks_ == 1) starts; body: the
  // program; finish: registers back to the Machine, texkill lanes, the step count, the next chunk or exit.
  L::BasicBlock* entry = NewBlock("entry");
  L::BasicBlock* head = NewBlock("chunk");
  L::BasicBlock* body = NewBlock("body");
  finish_ = NewBlock("finish");
  exit_ = NewBlock("exit");
  EB.SetInsertPoint(entry);
  auto field = [&](size_t off, L::Type* t) { return EB.CreateLoad(t, EB.CreateConstGEP1_64(i8, ctx_, off)); };
  L::Value* regsBase = field(offsetof(Ctx, regs), ptr);
  cf_ = field(offsetof(Ctx, cf), ptr);
  nf_ = field(offsetof(Ctx, nf), i64);
  ci_ = field(offsetof(Ctx, ci), ptr);
  ni_ = field(offsetof(Ctx, ni), i64);
  cb_ = field(offsetof(Ctx, cb), ptr);
  nb_ = field(offsetof(Ctx, nb), i64);
  stepLimit_ = field(offsetof(Ctx, stepLimit), i64);
  if (frag_) LoadFragmentBatch(field(offsetof(Ctx, frag), ptr));
  m_ = Slot(vm, "m");
  steps_ = Slot(i64, "steps");
  killed_ = Slot(vm, "killed");
  auto* buf = L::ArrayType::get(f32, uint64_t(4 * W_));
  spillA_ = Slot(buf, "a");
  spillB_ = Slot(buf, "b");
  spillC_ = Slot(buf, "c");
  spillOut_ = Slot(buf, "out");
  for (auto& d : d_) d = Slot(vf, "d");
  for (auto& [key, slots] : cache_)
    for (auto& sl : slots) sl = Slot(vf, "reg");
  B.SetInsertPoint(head);
  L::PHINode* chunk = B.CreatePHI(i64, 2, "k");
  chunk->addIncoming(L::ConstantInt::get(i64, 0), entry);
  regs_ = B.CreateGEP(f32, regsBase, B.CreateMul(chunk, L::ConstantInt::get(i64, uint64_t(W_))));
  B.CreateStore(AllTrue(), m_);
  B.CreateStore(L::ConstantInt::get(i64, 0), steps_);
  B.CreateStore(AllFalse(), killed_);
  for (auto& d : d_) B.CreateStore(C(0), d);  // the interpreter's `V d{}`
  for (auto& [key, slots] : cache_)
    for (int c = 0; c < 4; ++c) St(slots[size_t(c)], B.CreateAlignedLoad(vf, RegPtr(File(key.first), key.second, c), L::Align(4)));
  if (frag_) Interpolation(chunk);
  B.CreateBr(body);
  B.SetInsertPoint(exit_);
  statusPhi_ = B.CreatePHI(i32, 4, "status");
  B.SetInsertPoint(body);
  if (!Body(0, 0, true)) return done(false);
  EB.CreateBr(head);
  B.SetInsertPoint(finish_);
  for (auto& key : written_) {
    if (!cache_.count(key)) continue;
    const auto& slots = cache_.at(key);
    for (int c = 0; c < 4; ++c)
      B.CreateAlignedStore(Ld(slots[size_t(c)]), RegPtr(File(key.first), key.second, c), L::Align(4));
  }
  L::Value* killedAt = B.CreateConstGEP1_64(i8, ctx_, offsetof(Ctx, killed));
  L::Value* k = B.CreateZExtOrTrunc(B.CreateBitCast(Ld(killed_), iL), i64);
  k = B.CreateShl(k, B.CreateMul(chunk, L::ConstantInt::get(i64, uint64_t(W_))));
  B.CreateStore(B.CreateOr(B.CreateLoad(i64, killedAt), k), killedAt);
  L::Value* steps = Ld(steps_);
  B.CreateStore(steps, B.CreateConstGEP1_64(i8, ctx_, offsetof(Ctx, steps)));  // the same in every chunk
  L::Value* over = B.CreateICmpUGT(steps, stepLimit_);
  L::Value* st = B.CreateSelect(over, L::ConstantInt::get(i32, uint64_t(ExecStatus::StepLimit)), L::ConstantInt::get(i32, 0));
  if (frag_) {  // the depth test and colour writes of the chunk's quads, unless the step limit stopped the batch
    L::BasicBlock* stop = NewBlock("limit");
    L::BasicBlock* out = NewBlock("out");
    B.CreateCondBr(over, stop, out);
    B.SetInsertPoint(stop);
    statusPhi_->addIncoming(st, stop);
    B.CreateBr(exit_);
    B.SetInsertPoint(out);
    FragmentOutput(chunk);
  }
  L::Value* next = B.CreateAdd(chunk, L::ConstantInt::get(i64, 1));
  chunk->addIncoming(next, B.GetInsertBlock());
  statusPhi_->addIncoming(st, B.GetInsertBlock());
  L::Value* more = B.CreateAnd(B.CreateICmpULT(next, L::ConstantInt::get(i64, uint64_t(chunks_))), B.CreateNot(over));
  // (the fused function stops after the last chunk with quads: the others' lanes are written nowhere, and a
  // straight-line program's step count is the same in every chunk)
  if (frag_) more = B.CreateAnd(more, B.CreateICmpSLT(B.CreateMul(next, I64(W_ / 4)), fN_));
  B.CreateCondBr(more, head, exit_);
  B.SetInsertPoint(exit_);
  B.CreateRet(statusPhi_);
  return done(true);
}

// ---- the fused fragment function (FragmentLayout, vm/exec/engine.h; the operations of vm/raster/tile.cpp's
// Tile::Interpolate and Tile::Flush) ----

void Tx::LoadFragmentBatch(L::Value* fb) {
  auto field = [&](size_t off, L::Type* t) { return EB.CreateLoad(t, EB.CreateConstGEP1_64(i8, fb, off)); };
  fN_ = EB.CreateSExt(field(offsetof(FragmentBatch, n), i32), i64);
  fSlot_ = field(offsetof(FragmentBatch, slot), ptr);
  fPlanes_ = field(offsetof(FragmentBatch, planes), ptr);
  fDx_ = field(offsetof(FragmentBatch, dx), ptr);
  fDy_ = field(offsetof(FragmentBatch, dy), ptr);
  fZ_ = field(offsetof(FragmentBatch, z), ptr);
  fQi_ = field(offsetof(FragmentBatch, qi), ptr);
  fLive_ = field(offsetof(FragmentBatch, live), i64);
  fDepth_ = field(offsetof(FragmentBatch, depth), ptr);
  fColor_ = field(offsetof(FragmentBatch, color), ptr);
  fPixels_ = EB.CreateConstGEP1_64(i8, fb, offsetof(FragmentBatch, pixels));
}

// Vectors of equal width joined in order (a power-of-two count).
L::Value* Tx::Concat(std::vector<L::Value*> parts) {
  while (parts.size() > 1) {
    std::vector<L::Value*> next;
    for (size_t i = 0; i + 1 < parts.size(); i += 2) {
      const unsigned n = L::cast<L::FixedVectorType>(parts[i]->getType())->getNumElements();
      std::vector<int> idx;
      for (unsigned k = 0; k < 2 * n; ++k) idx.push_back(int(k));
      next.push_back(B.CreateShuffleVector(parts[i], parts[i + 1], idx));
    }
    parts = std::move(next);
  }
  return parts[0];
}

// The chunk's interpolated inputs, into the registers (their cached values) before the program: per lane the
// planes of its quad's slot (all the chunk's quads of one triangle, the common case: the coefficients broadcast;
// else built quad by quad), q = (c + a dx) + b dy of 1/w, 0 -> 1e-30, r = 1 / q, each component ((c + a dx) +
// b dy) * r; lanes of quads at or past n get 0 (Tile::Flush's zeros of a partial batch).
void Tx::Interpolation(L::Value* chunk) {
  const int QW = W_ / 4;
  const size_t planes = 1 + frag_->comps.size(), stride = frag_->planeStride;
  L::Value* q0 = B.CreateMul(chunk, I64(QW));
  L::Value* qLast = B.CreateAdd(q0, I64(QW - 1));
  auto slotAt = [&](L::Value* q) { return B.CreateSExt(B.CreateLoad(i32, B.CreateGEP(i32, fSlot_, q)), i64); };
  L::Value* s0 = slotAt(q0);
  L::Value* uniform = B.CreateAnd(B.CreateICmpSLT(qLast, fN_), B.CreateICmpEQ(s0, slotAt(qLast)));
  L::BasicBlock* one = NewBlock("planes1");
  L::BasicBlock* each = NewBlock("planesq");
  L::BasicBlock* join = NewBlock("interp");
  B.CreateCondBr(uniform, one, each);
  auto coef = [&](L::Value* base, size_t k) {
    return B.CreateLoad(f32, B.CreateGEP(f32, fPlanes_, B.CreateAdd(base, I64(int64_t(k)))));
  };
  std::vector<L::Value*> fast(3 * planes), slow(3 * planes);
  B.SetInsertPoint(one);
  {
    L::Value* base = B.CreateMul(s0, I64(int64_t(stride)));
    for (size_t k = 0; k < 3 * planes; ++k) fast[k] = B.CreateVectorSplat(unsigned(W_), coef(base, k));
    B.CreateBr(join);
  }
  B.SetInsertPoint(each);
  {
    std::vector<L::Value*> bases;
    for (int j = 0; j < QW; ++j) {
      L::Value* q = B.CreateAdd(q0, I64(j));
      L::Value* sq = B.CreateSelect(B.CreateICmpSLT(q, fN_), slotAt(q), s0);
      bases.push_back(B.CreateMul(sq, I64(int64_t(stride))));
    }
    for (size_t k = 0; k < 3 * planes; ++k) {
      std::vector<L::Value*> parts;
      for (int j = 0; j < QW; ++j) parts.push_back(B.CreateVectorSplat(4, coef(bases[size_t(j)], k)));
      slow[k] = Concat(parts);
    }
    B.CreateBr(join);
  }
  B.SetInsertPoint(join);
  std::vector<L::Value*> pc(3 * planes);
  for (size_t k = 0; k < 3 * planes; ++k) {
    L::PHINode* phi = B.CreatePHI(vf, 2);
    phi->addIncoming(fast[k], one);
    phi->addIncoming(slow[k], each);
    pc[k] = phi;
  }
  L::Value* l0 = B.CreateMul(chunk, I64(W_));
  // (a quad's offsets at a time: tile.cpp has just stored them four floats at a time, and one wider load of
  // several such stores would wait for them to retire instead of forwarding them)
  auto offsets = [&](L::Value* base) {
    std::vector<L::Value*> parts;
    for (int j = 0; j < QW; ++j)
      parts.push_back(B.CreateAlignedLoad(L::FixedVectorType::get(f32, 4), B.CreateGEP(f32, base, B.CreateAdd(l0, I64(4 * j))), L::Align(4)));
    return Concat(parts);
  };
  L::Value* dx = offsets(fDx_);
  L::Value* dy = offsets(fDy_);
  auto plane = [&](size_t k) {  // `(c + a dx) + b dy`
    return B.CreateFAdd(B.CreateFAdd(pc[3 * k], B.CreateFMul(pc[3 * k + 1], dx)), B.CreateFMul(pc[3 * k + 2], dy));
  };
  L::Value* iw = plane(0);
  iw = Sel(B.CreateFCmpOEQ(iw, C(0)), C(1e-30f), iw);
  L::Value* r = B.CreateFDiv(C(1), iw);
  L::Value* lanes = B.CreateAdd(B.CreateVectorSplat(unsigned(W_), l0), LaneIota());
  L::Value* in = B.CreateICmpSLT(lanes, B.CreateVectorSplat(unsigned(W_), B.CreateMul(fN_, I64(4))));
  for (size_t k = 0; k + 1 < planes; ++k) {
    const FragmentLayout::Comp& c = frag_->comps[k];
    Store(c.file, c.index, c.comp, Sel(in, B.CreateFMul(plane(k + 1), r), C(0)));
  }
}

// After the program (the chunk's registers final): quad by quad in lane order, the pixels that are covered, not
// killed and nearer than the tile's depth (`z < old`, false for NaN) take their depth and oC0 (Tile::Flush).
void Tx::FragmentOutput(L::Value* chunk) {
  const int QW = W_ / 4;
  L::Value* l0 = B.CreateMul(chunk, I64(W_));
  L::Value* live = B.CreateLShr(fLive_, l0);
  L::Value* killed = B.CreateZExtOrTrunc(B.CreateBitCast(Ld(killed_), iL), i64);
  L::Value* out = B.CreateAnd(live, B.CreateNot(killed));
  V4 color;
  for (int c = 0; c < 4; ++c) color[size_t(c)] = Read(File::ColorOut, 0, c);
  auto* v4 = L::FixedVectorType::get(f32, 4);
  auto* m4 = L::FixedVectorType::get(i1, 4);
  auto* i4 = L::IntegerType::get(c_, 4);
  for (int j = 0; j < QW; ++j) {
    L::Value* m = B.CreateAnd(B.CreateLShr(out, I64(4 * j)), I64(15));
    L::BasicBlock* quad = NewBlock("quad");
    L::BasicBlock* cont = NewBlock("quadnext");
    B.CreateCondBr(B.CreateICmpNE(m, I64(0)), quad, cont);
    B.SetInsertPoint(quad);
    L::Value* q = B.CreateAdd(B.CreateMul(chunk, I64(QW)), I64(j));
    L::Value* qi = B.CreateSExt(B.CreateLoad(i32, B.CreateGEP(i32, fQi_, q)), i64);
    L::Value* tz = B.CreateGEP(f32, fDepth_, B.CreateMul(qi, I64(4)));
    L::Value* tc = B.CreateGEP(f32, fColor_, B.CreateMul(qi, I64(16)));
    L::Value* z = B.CreateAlignedLoad(v4, B.CreateGEP(f32, fZ_, B.CreateMul(q, I64(4))), L::Align(4));
    L::Value* old = B.CreateAlignedLoad(v4, tz, L::Align(16));
    L::Value* ok = B.CreateAnd(B.CreateBitCast(B.CreateTrunc(m, i4), m4), B.CreateFCmpOLT(z, old));
    B.CreateAlignedStore(Sel(ok, z, old), tz, L::Align(16));
    for (int c = 0; c < 4; ++c) {
      L::Value* cq = B.CreateShuffleVector(color[size_t(c)], {4 * j, 4 * j + 1, 4 * j + 2, 4 * j + 3});
      L::Value* at = B.CreateConstGEP1_64(f32, tc, uint64_t(4 * c));
      B.CreateAlignedStore(Sel(ok, cq, B.CreateAlignedLoad(v4, at, L::Align(16))), at, L::Align(16));
    }
    L::Value* pass = B.CreateZExt(B.CreateUnaryIntrinsic(L::Intrinsic::ctpop, B.CreateBitCast(ok, i4)), i64);
    B.CreateStore(B.CreateAdd(B.CreateLoad(i64, fPixels_), pass), fPixels_);
    B.CreateBr(cont);
    B.SetInsertPoint(cont);
  }
}

// Straight-line programs without texture reads run in chunks of the host's vector width: every lane is then
// independent of the others but for its quad (dsx/dsy), and the interpreter's batch-wide decisions (skipping a
// block whose mask is empty, the step count) cannot differ between chunks.
bool Chunkable(const Program& p) {
  for (size_t pc = 0; pc < p.code.size(); ++pc) {
    switch (p.code[pc].op) {
      case Opcode::If: case Opcode::Ifc: case Opcode::Else: case Opcode::Endif: case Opcode::Rep: case Opcode::Loop:
      case Opcode::Endrep: case Opcode::Endloop: case Opcode::Break: case Opcode::Breakc: case Opcode::Breakp:
      case Opcode::Call: case Opcode::Callnz: case Opcode::Label:
      case Opcode::Tex: case Opcode::Texldl: case Opcode::Texldd: return false;
      case Opcode::Ret:
        if (pc + 1 != p.code.size()) return false;
        break;
      default: break;
    }
  }
  return true;
}

}  // namespace

bool Translate(const Program& p, const Layout& layout, const std::string& name, llvm::Module& m, int chunkLanes,
               std::string& why, const FragmentLayout* frag) {
  int w = layout.lanes;
  if (chunkLanes >= 4 && chunkLanes % 4 == 0 && layout.lanes % chunkLanes == 0 && Chunkable(p)) w = chunkLanes;
  if (frag && (!p.version.IsPixel() || frag->planeStride != 3 * (1 + frag->comps.size()))) {
    why = "not a fragment layout of this pixel shader";
    return false;
  }
  if (frag)
    for (const FragmentLayout::Comp& c : frag->comps)
      if (!IsRegisterFile(c.file) || c.index < 0 || c.index >= layout.size[size_t(c.file)] || c.comp < 0 || c.comp > 3) {
        why = "an interpolated input beyond its file";
        return false;
      }
  Tx t(p, layout, m, w, frag);
  return t.Run(name, why);
}

}  // namespace hlslc::vm::jit

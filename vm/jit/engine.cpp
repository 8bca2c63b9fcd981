// The ORC JIT: one LLJIT per Engine, the host CPU as the target (the JIT runs on the machine it compiles for;
// the AOT build stays portable), no FP contraction, the O2 pipeline; compiled programs are cached by content.
#include <llvm/ExecutionEngine/Orc/ExecutionUtils.h>
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>
#include <llvm/ExecutionEngine/Orc/LLJIT.h>
#include <llvm/ExecutionEngine/Orc/ThreadSafeModule.h>
#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/IR/Verifier.h>
#include <llvm/Passes/PassBuilder.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Support/raw_ostream.h>
#include <llvm/MC/MCSubtargetInfo.h>
#include <llvm/Target/TargetMachine.h>

#include <map>
#include <mutex>

#include "vm/jit/adapter.h"
#include "vm/jit/jit.h"
#include "vm/jit/translate.h"

namespace hlslc::vm::jit {

struct Engine::State {
  Engine* engine = nullptr;
  std::mutex m;  // the cache and the JIT: tile workers prepare fragment functions concurrently
  std::unique_ptr<llvm::orc::LLJIT> jit;
  std::unique_ptr<llvm::TargetMachine> tm;
  std::map<std::string, ShaderFn> cache;
  int next = 0;
  std::string lastIr;
  int chunkLanes = 4;  // floats per vector register of the host: 4 (SSE), 8 (AVX), 16 (AVX-512)
};

namespace {

ShaderFn Build(Engine::State& s, const Program& p, const FragmentLayout* frag, std::string& why);

class Runner : public BatchRunner {
 public:
  Runner(ShaderFn fn, Engine::State& s, const Program& p) : fn_(fn), s_(s), p_(p) {}
  ExecStatus Run(Machine& m) override { return Invoke(fn_, m); }
  bool PrepareFragments(const FragmentLayout& layout) override {
    if (!s_.engine->fragments || !p_.version.IsPixel()) return false;
    std::string why;
    frag_ = Build(s_, p_, &layout, why);
    if (frag_) {
      std::lock_guard<std::mutex> lock(s_.m);
      ++s_.engine->fragmentStages;
    }
    return frag_ != nullptr;
  }
  ExecStatus RunFragments(Machine& m, FragmentBatch& b) override { return Invoke(frag_, m, &b); }

 private:
  ShaderFn fn_, frag_ = nullptr;
  Engine::State& s_;
  const Program& p_;
};

// The program's content (the cache key): everything translation reads.
std::string Key(const Program& p) {
  std::string k;
  auto put = [&](auto v) { k.append(reinterpret_cast<const char*>(&v), sizeof v); };
  put(int(p.version.IsPixel()));
  put(p.version.major);
  put(p.version.minor);
  auto src = [&](const XSrc& s) {
    put(s.file), put(s.index), put(s.swz), put(s.mod), put(s.relative), put(s.relFile), put(s.relComp);
  };
  for (const XInst& x : p.code) {
    put(x.op), put(x.control), put(x.dst.file), put(x.dst.index), put(x.dst.mask), put(x.dst.sat), put(x.dst.pp),
        put(x.dst.shift), put(x.nsrc), put(x.predicated), put(x.target);
    for (int i = 0; i < x.nsrc; ++i) src(x.src[size_t(i)]);
    if (x.predicated) src(x.pred);
  }
  return k;
}

std::string Text(llvm::Error e) { return llvm::toString(std::move(e)); }

// The compiled function of `p` (with `frag`: its fused fragment function for that layout), from the cache or
// compiled now; null with `why`.
ShaderFn Build(Engine::State& s, const Program& p, const FragmentLayout* frag, std::string& why) {
  std::string key = Key(p);
  if (frag) {
    key += "frag";
    auto put = [&](auto v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
    put(frag->planeStride);
    for (const FragmentLayout::Comp& c : frag->comps) put(c.file), put(c.index), put(c.comp);
  }
  std::lock_guard<std::mutex> lock(s.m);
  auto it = s.cache.find(key);
  if (it != s.cache.end()) return it->second;
  Layout layout;
  if (!LayoutOf(p, layout)) {
    why = "the machine's register layout is not the one the JIT was written for";
    return nullptr;
  }
  auto ctx = std::make_unique<llvm::LLVMContext>();
  auto mod = std::make_unique<llvm::Module>("hlslc", *ctx);
  mod->setDataLayout(s.tm->createDataLayout());
  mod->setTargetTriple(s.tm->getTargetTriple().str());
  std::string name = "hlslc_shader_" + std::to_string(s.next++);
  if (!Translate(p, layout, name, *mod, s.chunkLanes, why, frag)) return nullptr;
  std::string verify;
  llvm::raw_string_ostream vs(verify);
  if (llvm::verifyModule(*mod, &vs)) {
    why = "internal error: the translated function does not verify: " + vs.str();
    return nullptr;
  }
  {
    llvm::LoopAnalysisManager lam;
    llvm::FunctionAnalysisManager fam;
    llvm::CGSCCAnalysisManager cgam;
    llvm::ModuleAnalysisManager mam;
    llvm::PassBuilder pb(s.tm.get());
    pb.registerModuleAnalyses(mam);
    pb.registerCGSCCAnalyses(cgam);
    pb.registerFunctionAnalyses(fam);
    pb.registerLoopAnalyses(lam);
    pb.crossRegisterProxies(lam, fam, cgam, mam);
    llvm::ModulePassManager mpm = pb.buildPerModuleDefaultPipeline(llvm::OptimizationLevel::O2);
    mpm.run(*mod, mam);
  }
  if (s.engine->keepIr) {
    s.lastIr.clear();
    llvm::raw_string_ostream os(s.lastIr);
    mod->print(os, nullptr);
  }
  if (llvm::Error err = s.jit->addIRModule(llvm::orc::ThreadSafeModule(std::move(mod), std::move(ctx)))) {
    why = "the JIT failed: " + Text(std::move(err));
    return nullptr;
  }
  auto sym = s.jit->lookup(name);
  if (!sym) {
    why = "the JIT failed: " + Text(sym.takeError());
    return nullptr;
  }
  ShaderFn fn = sym->toPtr<ShaderFn>();
  s.cache.emplace(std::move(key), fn);
  return fn;
}

}  // namespace

Engine::Engine() : s_(std::make_unique<State>()) { s_->engine = this; }
Engine::~Engine() = default;

std::unique_ptr<Engine> Engine::Create(std::string& error) {
  llvm::InitializeNativeTarget();
  llvm::InitializeNativeTargetAsmPrinter();
  auto jtmb = llvm::orc::JITTargetMachineBuilder::detectHost();
  if (!jtmb) {
    error = "the JIT cannot target this machine: " + Text(jtmb.takeError());
    return nullptr;
  }
  jtmb->getOptions().AllowFPOpFusion = llvm::FPOpFusion::Strict;  // a * b + c stays two roundings
  jtmb->setCodeGenOptLevel(llvm::CodeGenOptLevel::Aggressive);
  auto tm = jtmb->createTargetMachine();
  if (!tm) {
    error = "the JIT cannot target this machine: " + Text(tm.takeError());
    return nullptr;
  }
  auto jit = llvm::orc::LLJITBuilder().setJITTargetMachineBuilder(std::move(*jtmb)).create();
  if (!jit) {
    error = "the JIT cannot start: " + Text(jit.takeError());
    return nullptr;
  }
  std::unique_ptr<Engine> e(new Engine());
  e->s_->tm = std::move(*tm);
  const llvm::MCSubtargetInfo* sti = e->s_->tm->getMCSubtargetInfo();
  e->s_->chunkLanes = sti->checkFeatures("+avx512f") ? 16 : sti->checkFeatures("+avx") ? 8 : 4;
  e->s_->jit = std::move(*jit);
  llvm::orc::LLJIT& j = *e->s_->jit;
  llvm::orc::SymbolMap syms;
  for (const Helper& h : Helpers())
    syms[j.mangleAndIntern(h.name)] = {llvm::orc::ExecutorAddr::fromPtr(h.address),
                                       llvm::JITSymbolFlags::Exported | llvm::JITSymbolFlags::Callable};
  if (llvm::Error err = j.getMainJITDylib().define(llvm::orc::absoluteSymbols(std::move(syms)))) {
    error = "the JIT cannot start: " + Text(std::move(err));
    return nullptr;
  }
  // what LLVM itself may call (memset, roundevenf on CPUs without SSE4.1, ...): the process's libraries
  auto gen = llvm::orc::DynamicLibrarySearchGenerator::GetForCurrentProcess(j.getDataLayout().getGlobalPrefix());
  if (!gen) {
    error = "the JIT cannot start: " + Text(gen.takeError());
    return nullptr;
  }
  j.getMainJITDylib().addGenerator(std::move(*gen));
  return e;
}

std::string Engine::Target() const {
  return s_->tm->getTargetCPU().str() + ", batches of " + std::to_string(kLanes) + " lanes, straight-line code in chunks of " +
         std::to_string(s_->chunkLanes);
}

const std::string& Engine::LastIr() const { return s_->lastIr; }

std::unique_ptr<BatchRunner> Engine::Prepare(const Program& p, const Numerics& n, std::string& why) {
  // The models the JIT implements: fp32 with exact math and IEEE 0 * inf (the effective precision, as
  // Machine::SetNumerics computes it: vertex shaders run fp32 under fp24/fp16/pp).
  bool floatPixel = p.version.IsPixel() && p.version.major >= 2;
  Precision effective = n.precision == Precision::Ref || floatPixel ? n.precision : Precision::Fp32;
  if (p.version.IsPixel() && p.version.major == 1) why = "ps_1_x (fixed point) runs on the interpreter";
  else if (effective != Precision::Fp32) why = "precision " + std::string(PrecisionName(effective)) + " runs on the interpreter";
  else if (n.math != MathMode::Exact) why = "math d3d9 runs on the interpreter";
  else if (n.zeroTimesInf != ZeroTimesInf::Nan) why = "zero-times-inf zero runs on the interpreter";
  std::unique_ptr<BatchRunner> r = Compile(p, why);
  if (r) ++prepared;
  else fallbacks.push_back(std::string(p.version.IsPixel() ? "pixel" : "vertex") + " shader: " + why);
  return r;
}

std::unique_ptr<BatchRunner> Engine::Compile(const Program& p, std::string& why) {
  if (!why.empty()) return nullptr;
  ShaderFn fn = Build(*s_, p, nullptr, why);
  if (!fn) return nullptr;
  return std::make_unique<Runner>(fn, *s_, p);
}

}  // namespace hlslc::vm::jit

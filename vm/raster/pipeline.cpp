#include "vm/raster/pipeline.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <chrono>
#include <thread>

#include "vm/raster/raster.h"

namespace hlslc::vm {

using namespace raster;

void Target::Resize(int w, int h, std::array<float, 4> clear) {
  width = w;
  height = h;
  // one pass over each buffer, in runs of rows over the threads of the last draw into this target (the clear is
  // part of the frame, as a GPU's); the storage of the last frame is kept when the size repeats
  const size_t n = size_t(w) * size_t(h);
  rgba.resize(n * 4);
  depth.resize(n);
  constexpr size_t kRun = 64 * 1024;  // pixels per task
  const int threads = scratch.Threads();
  raster::ParallelFor(scratch.Get().pool, threads, (n + kRun - 1) / kRun, [&](size_t r) {
    const size_t first = r * kRun, last = std::min(n, first + kRun);
    float* p = rgba.data() + first * 4;
    for (size_t i = first; i < last; ++i, p += 4)
      for (int c = 0; c < 4; ++c) p[c] = clear[size_t(c)];
    std::fill(depth.data() + first, depth.data() + last, 1.0f);
  });
}

void Target::SetSize(int w, int h) {
  width = w;
  height = h;
  const size_t n = size_t(w) * size_t(h);
  rgba.resize(n * 4);
  depth.resize(n);
}

DrawScratch::DrawScratch() = default;
DrawScratch::DrawScratch(const DrawScratch&) {}
DrawScratch::DrawScratch(DrawScratch&&) noexcept = default;
DrawScratch& DrawScratch::operator=(const DrawScratch&) { return *this; }
DrawScratch& DrawScratch::operator=(DrawScratch&&) noexcept = default;
DrawScratch::~DrawScratch() = default;
int DrawScratch::Threads() const { return p_ ? p_->threads : 1; }
raster::Scratch& DrawScratch::Get() {
  if (!p_) p_ = std::make_unique<raster::Scratch>();
  return *p_;
}

namespace {

bool LinkVaryings(const Program& vs, const Program& ps, std::vector<Varying>& out, std::string& error) {
  auto vsOutput = [&](isa::DclUsage usage, int index, File& f, int& reg) {
    if (vs.version.major >= 3) {
      for (const auto& d : vs.decls)
        if (d.file == File::Output && d.usage == usage && d.usageIndex == index) {
          f = File::Output;
          reg = d.index;
          return true;
        }
      return false;
    }
    if (usage == isa::DclUsage::TexCoord && index < 8) {
      f = File::Output;
      reg = index;
      return true;
    }
    if (usage == isa::DclUsage::Color && index < 2) {
      f = File::AttrOut;
      reg = index;
      return true;
    }
    return false;
  };
  for (const auto& d : ps.decls) {
    // Varyings are v# and t#; samplers are bound, vPos and vFace come from the rasteriser, and a dcl of any
    // other file is not an input.
    if (d.file != File::Input && d.file != File::Texture) continue;
    isa::DclUsage usage = d.usage;
    int index = d.usageIndex;
    if (ps.version.major < 3) {
      usage = d.file == File::Texture ? isa::DclUsage::TexCoord : isa::DclUsage::Color;
      index = d.index;
    }
    Varying v{};
    v.psFile = d.file;
    v.psIndex = d.index;
    if (!vsOutput(usage, index, v.vsFile, v.vsIndex)) {
      error = fmt::format("the pixel shader reads {}{} but the vertex shader does not write it", isa::UsageName(usage), index);
      return false;
    }
    out.push_back(v);
  }
  return true;
}

// The components of input register (file, index) that the pixel shader can read: per source operand, the
// swizzle's selectors for the components the operation uses (the write mask's for component-wise operations,
// .xyz for dp3 and nrm's sum, every selector otherwise). All four when the analysis cannot tell: ps_1_x (texture
// instructions read t# implicitly), relative addressing of an input file, and an input as a destination
// (texkill). The rasteriser interpolates only these components: the others hold stale values nothing reads.
uint8_t InputReads(const Program& ps, File file, int index) {
  if (ps.version.major < 2) return 0xF;
  const auto isInput = [](File f) { return f == File::Input || f == File::Texture; };
  uint8_t reads = 0;
  for (const XInst& x : ps.code) {
    if (x.dst.file == file && x.dst.index == index) return 0xF;
    if (x.predicated && isInput(x.pred.file)) return 0xF;
    for (int k = 0; k < x.nsrc && k < 4; ++k) {
      const XSrc& s = x.src[size_t(k)];
      if (s.relative && isInput(s.file)) return 0xF;
      if (s.file != file) continue;
      // m4x4 .. m3x2 read rows index .. index + 3 of their second source
      const bool matrix = k == 1 && (x.op == isa::Opcode::M4x4 || x.op == isa::Opcode::M4x3 || x.op == isa::Opcode::M3x4 ||
                                     x.op == isa::Opcode::M3x3 || x.op == isa::Opcode::M3x2);
      if (matrix ? (index < s.index || index > s.index + 3) : s.index != index) continue;
      uint8_t used = 0xF;  // the components of the operand the operation reads
      switch (x.op) {
        case isa::Opcode::Mov: case isa::Opcode::Add: case isa::Opcode::Sub: case isa::Opcode::Mul:
        case isa::Opcode::Mad: case isa::Opcode::Min: case isa::Opcode::Max: case isa::Opcode::Slt:
        case isa::Opcode::Sge: case isa::Opcode::Cmp: case isa::Opcode::Lrp: case isa::Opcode::Frc:
        case isa::Opcode::Abs: case isa::Opcode::Dsx: case isa::Opcode::Dsy:
          used = x.dst.mask;
          break;
        case isa::Opcode::Dp3: used = 0x7; break;
        case isa::Opcode::Nrm: used = uint8_t(0x7 | x.dst.mask); break;
        default: break;
      }
      for (int c = 0; c < 4; ++c)
        if ((used >> c) & 1) reads = uint8_t(reads | (1 << (s.swz[size_t(c)] & 3)));
    }
  }
  return reads;
}

int PositionRegister(const Program& vs, File& f) {
  if (vs.version.major >= 3) {
    for (const auto& d : vs.decls)
      if (d.file == File::Output && d.usage == isa::DclUsage::Position && d.usageIndex == 0) {
        f = File::Output;
        return d.index;
      }
    return -1;
  }
  f = File::RastOut;
  return 0;
}

// The tiles of a clearing draw that it did not reach (it failed before or among them): cleared here.
void ClearTilesLeft(Target& target, const std::array<float, 4>& clear, const std::vector<uint8_t>& done) {
  const int tilesX = (target.width + kTile - 1) / kTile, tilesY = (target.height + kTile - 1) / kTile;
  const size_t W = size_t(target.width);
  for (int ty = 0; ty < tilesY; ++ty)
    for (int tx = 0; tx < tilesX; ++tx) {
      if (done[size_t(ty * tilesX + tx)]) continue;
      const int x0 = tx * kTile, x1 = std::min(target.width, x0 + kTile);
      for (int y = ty * kTile; y < std::min(target.height, (ty + 1) * kTile); ++y)
        for (int x = x0; x < x1; ++x) {
          const size_t at = size_t(y) * W + size_t(x);
          for (size_t c = 0; c < 4; ++c) target.rgba[at * 4 + c] = clear[c];
          target.depth[at] = 1.0f;
        }
    }
}

bool DrawTiles(const Mesh& mesh, ShaderBinding& vsb, ShaderBinding& psb, Cull cull, Target& target, DrawStats& stats,
               std::string& error, const DrawOptions& options) {
  const Numerics& numerics = options.numerics;
  const Program& vs = *vsb.program;
  const Program& ps = *psb.program;
  std::vector<Varying> varyings;
  if (!LinkVaryings(vs, ps, varyings, error)) return false;
  for (Varying& v : varyings) v.psReads = InputReads(ps, v.psFile, v.psIndex);
  File posFile;
  int posReg = PositionRegister(vs, posFile);
  if (posReg < 0) {
    error = "the vertex shader does not write a position";
    return false;
  }
  // Vertex inputs by usage.
  std::vector<std::pair<int, const Attribute*>> inputs;
  for (const auto& d : vs.decls) {
    if (d.file != File::Input) continue;
    const Attribute* a = nullptr;
    for (const Attribute& at : mesh.attributes)
      if (at.usage == d.usage && at.index == d.usageIndex) a = &at;
    if (!a) {
      error = fmt::format("the vertex shader reads {}{} but the mesh has no such attribute", isa::UsageName(d.usage), d.usageIndex);
      return false;
    }
    inputs.push_back({d.index, a});
  }
  // Constants: the program's defs override the application's (as D3D9 does).
  auto withDefs = [](const Program& p, Constants c) {
    for (auto& [r, v] : p.defs) {
      if (c.f.size() <= size_t(r)) c.f.resize(size_t(r) + 1);
      c.f[size_t(r)] = v;
    }
    for (auto& [r, v] : p.defis) {
      if (c.i.size() <= size_t(r)) c.i.resize(size_t(r) + 1);
      c.i[size_t(r)] = v;
    }
    for (auto& [r, v] : p.defbs) {
      if (c.b.size() <= size_t(r)) c.b.resize(size_t(r) + 1);
      c.b[size_t(r)] = v;
    }
    return c;
  };
  Constants vsc = withDefs(vs, vsb.constants), psc = withDefs(ps, psb.constants);

  // ---- vertex shading, kLanes vertices at a time ----
  size_t n = mesh.VertexCount();
  int threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  Scratch& scratch = target.scratch.Get();
  scratch.threads = threads;
  ClipVertices& verts = scratch.verts;
  verts.stride = 4 + varyings.size() * 4;
  verts.count = n;
  verts.data.resize(n * verts.stride);  // every float is written below
  SizeProjection(verts, varyings.size(), scratch);
  // Vertex batches over the threads: batch b always holds vertices 64b..64b+63, so which thread shades it changes
  // no bit (nor the instruction count, a sum over batches); the error is the first failing batch's.
  const size_t batches = (n + kLanes - 1) / kLanes;
  // (each thread at least kMinBatches: below that, starting and joining a thread costs more than it saves, most
  // of all on a loaded machine, where the join waits for a thread the scheduler has not run yet)
  constexpr size_t kMinBatches = 64;
  const int vsThreads = std::max(1, std::min(threads, int(batches / kMinBatches)));
  struct VertexWorker {
    VertexWorker(const Program& p, const Numerics& num) : vm(p, num) {}
    Machine vm;
    std::unique_ptr<ShaderRunner> runner;
    size_t failedBatch = SIZE_MAX;
    ExecStatus status = ExecStatus::Ok;
  };
  std::vector<std::unique_ptr<VertexWorker>> vsWorkers;
  for (int i = 0; i < vsThreads; ++i) {
    auto w = std::make_unique<VertexWorker>(vs, numerics);
    w->runner = options.runners ? options.runners(vs, numerics) : nullptr;
    Machine& vm = w->vm;
    vm.runner = w->runner.get();
    vm.SetConstants(&vsc);
    vm.SetSamplers(&vsb.samplers);
    std::vector<std::pair<File, int>> set;  // every lane of the vertex inputs is set before each batch
    for (auto& [reg, attr] : inputs) set.push_back({File::Input, reg});
    vm.SetInputs(set);
    vsWorkers.push_back(std::move(w));
  }
  stats.vsPrecision = vsWorkers[0]->vm.EffectivePrecision();
  std::atomic<size_t> nextBatch{0};
  auto shadeVertices = [&](VertexWorker& w) {
    Machine& vm = w.vm;
    const Vec& pos = vm.Reg(posFile, posReg);
    std::vector<const Vec*> outs;
    for (const Varying& v : varyings) outs.push_back(&vm.Reg(v.vsFile, v.vsIndex));
    for (size_t b = nextBatch++; b < batches; b = nextBatch++) {
      const size_t base = b * kLanes;
      vm.Reset();
      for (auto& [reg, attr] : inputs) {
        Vec& r = vm.Reg(File::Input, reg);
        for (int l = 0; l < kLanes; ++l) {
          size_t i = std::min(base + size_t(l), n - 1);
          for (int c = 0; c < 4; ++c) r[size_t(c)][size_t(l)] = attr->data[i][size_t(c)];
        }
      }
      ExecStatus st = vm.Run();
      if (st != ExecStatus::Ok) {
        w.failedBatch = b;
        w.status = st;
        return;
      }
      for (int l = 0; l < kLanes && base + size_t(l) < n; ++l) {
        float* cv = &verts.data[(base + size_t(l)) * verts.stride];
        for (int c = 0; c < 4; ++c) cv[c] = pos[size_t(c)][size_t(l)];
        for (size_t k = 0; k < varyings.size(); ++k) {
          const bool colour = varyings[k].vsFile == File::AttrOut;
          for (int c = 0; c < 4; ++c) {
            float x = (*outs[k])[size_t(c)][size_t(l)];
            if (colour) x = std::clamp(x, 0.f, 1.f);  // colours are saturated
            cv[4 + k * 4 + size_t(c)] = x;
          }
        }
      }
      // projected here, while the batch's vertices are in the cache (a vertex's projection depends on it alone)
      ProjectVertices(verts, varyings.size(), target.width, target.height, base, std::min(n, base + kLanes), scratch);
    }
  };
  if (vsThreads > 1)
    scratch.pool.Run(vsThreads, [&](int i) { shadeVertices(*vsWorkers[size_t(i)]); });
  else
    shadeVertices(*vsWorkers[0]);
  const VertexWorker* failedVs = nullptr;
  for (auto& w : vsWorkers)
    if (w->status != ExecStatus::Ok && (!failedVs || w->failedBatch < failedVs->failedBatch)) failedVs = w.get();
  if (failedVs) {
    error = failedVs->status == ExecStatus::StepLimit
                ? fmt::format("vertex shader exceeded the step limit ({} instructions per vertex)", failedVs->vm.stepLimit)
                : "vertex shader execution failed";
    return false;
  }
  stats.vertices += n;
  for (auto& w : vsWorkers) stats.instructions += w->vm.stats.instructions;

  // ---- primitives ----
  DrawContext ctx;
  // Multiple render targets, where cheap: oC1..oC3 go to extra buffers the size of the target.
  ctx.writesColor = {true, false, false, false};
  for (const XInst& x : ps.code)
    if (x.dst.file == File::ColorOut && x.dst.index < 4) ctx.writesColor[x.dst.index] = true;
  for (int rt = 1; rt <= 3; ++rt)
    if (ctx.writesColor[size_t(rt)] && target.extra[size_t(rt - 1)].empty())
      target.extra[size_t(rt - 1)].assign(target.rgba.size(), 0.f);
  for (const XInst& x : ps.code)
    for (int k = 0; k < x.nsrc && k < 4; ++k) ctx.readsMisc = ctx.readsMisc || x.src[size_t(k)].file == File::Misc;
  for (const XInst& x : ps.code) {
    bool tex = x.op == isa::Opcode::Tex || x.op == isa::Opcode::Texldl || x.op == isa::Opcode::Texldd;
    // implicit LOD: tex/texldp/texldb (SM2+); ps_1_x texture reads take no LOD from the quad
    if (x.op == isa::Opcode::Dsx || x.op == isa::Opcode::Dsy || (tex && x.op == isa::Opcode::Tex && ps.version.major >= 2))
      stats.derivatives = true;
    if (tex) {
      int s = ps.version.major == 1 ? x.dst.index : x.src[1].index;
      if (s >= 0 && s < 16 && psb.samplers[size_t(s)].texture) stats.filtered = true;
    }
  }
  if (!SetupTriangles(mesh, verts, varyings.size(), cull, target.width, target.height, threads, scratch, stats, error)) return false;
  const Setup& setup = scratch.setup;
  ctx.ps = &ps;
  ctx.constants = &psc;
  ctx.samplers = &psb.samplers;
  ctx.numerics = numerics;
  ctx.varyings = &varyings;
  ctx.setup = &setup;
  ctx.target = &target;
  ctx.clear = options.clear ? &*options.clear : nullptr;

  // ---- tiles over threads (the image and the statistics do not depend on the thread count) ----
  const int tiles = int(setup.binSize.size());
  threads = std::max(1, std::min(threads, tiles));
  std::vector<std::unique_ptr<TileWorker>> workers;
  std::vector<std::unique_ptr<ShaderRunner>> psRunners;
  while (scratch.tileBuffers.size() < size_t(threads)) scratch.tileBuffers.push_back(std::make_unique<TileBuffers>());
  for (int i = 0; i < threads; ++i) {
    workers.push_back(std::make_unique<TileWorker>(ctx));
    workers.back()->buffers = scratch.tileBuffers[size_t(i)].get();
    if (options.runners) {
      psRunners.push_back(options.runners(ps, numerics));
      workers.back()->vm.runner = psRunners.back().get();
    }
  }
  stats.psPrecision = workers[0]->vm.EffectivePrecision();
  // With threads, the tiles with the most triangles go first (the thread that takes the last tile then waits
  // less); a tile's result does not depend on when or where it runs. Empty tiles only when the draw clears.
  std::vector<int>& order = scratch.tileOrder;
  order.clear();
  for (int t = 0; t < tiles; ++t)
    if (ctx.clear || setup.binSize[size_t(t)] != 0) order.push_back(t);
  if (threads > 1)
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return setup.binSize[size_t(a)] > setup.binSize[size_t(b)]; });
  TileSchedule schedule;
  schedule.order = &order;
  schedule.done = &scratch.tileDone;
  schedule.failedTile = tiles;
  if (threads > 1)
    scratch.pool.Run(threads, [&](int i) { RasterTiles(*workers[size_t(i)], schedule); });
  else
    RasterTiles(*workers[0], schedule);
  // the error of the first failing tile in tile order (the same whatever thread ran it)
  const TileWorker* failed = nullptr;
  for (auto& w : workers)
    if (!w->error.empty() && (!failed || w->failedTile < failed->failedTile)) failed = w.get();
  if (failed) {
    error = failed->error;
    return false;
  }
  for (auto& w : workers) {
    stats.pixels += w->stats.pixels;
    stats.quads += w->stats.quads;
    stats.instructions += w->vm.stats.instructions;
    stats.depthTested = stats.depthTested || w->stats.depthTested;
  }
  return true;
}

}  // namespace

bool Draw(const Mesh& mesh, ShaderBinding& vs, ShaderBinding& ps, Cull cull, Target& target, DrawStats& stats,
          std::string& error, const DrawOptions& options) {
  Scratch& scratch = target.scratch.Get();
  if (options.threads != 1) scratch.pool.Wake();  // the pool of the last draw, if it had one
  const size_t tiles = size_t((target.width + kTile - 1) / kTile) * size_t((target.height + kTile - 1) / kTile);
  scratch.tileDone.assign(tiles, 0);
  const bool ok = DrawTiles(mesh, vs, ps, cull, target, stats, error, options);
  if (options.clear) ClearTilesLeft(target, *options.clear, scratch.tileDone);
  return ok;
}

namespace raster {

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(m_);
    quit_ = true;
    generation_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

// A pool thread joins a run only while it is open: a thread that wakes after the calling thread has finished
// its share (so every item was taken: fn hands out items, not fixed shares) skips the run instead of making the
// caller wait for it; on a loaded machine a thread may get its turn long after the work is done.
void ThreadPool::Run(int n, const std::function<void(int)>& fn) {
  while (int(threads_.size()) < n - 1) {
    const int index = int(threads_.size()) + 1;
    threads_.emplace_back([this, index] { Worker(index); });
  }
  {
    std::lock_guard<std::mutex> lock(m_);
    job_ = &fn;
    width_ = n;
    const uint64_t g = generation_.load() + 1;
    open_.store(g);
    generation_.store(g, std::memory_order_release);
  }
  wake_.notify_all();
  fn(0);
  open_.store(0);
  while (active_.load() != 0) std::this_thread::yield();
}

void ThreadPool::Wake() {
  if (threads_.empty()) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    job_ = nullptr;
    width_ = 0;  // no thread takes part (open_ stays as it is)
    generation_.store(generation_.load() + 1, std::memory_order_release);
  }
  wake_.notify_all();
}

void ThreadPool::Worker(int index) {
  uint64_t seen = 0;
  for (;;) {
    // a little spinning first: the next stage of a draw usually follows within microseconds
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
    while (generation_.load(std::memory_order_acquire) == seen && std::chrono::steady_clock::now() < until)
      std::this_thread::yield();
    const std::function<void(int)>* job;
    int width;
    {
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return generation_.load() != seen; });
      seen = generation_.load();
      if (quit_) return;
      job = job_;
      width = width_;
    }
    if (index >= width) continue;
    active_.fetch_add(1);
    if (open_.load() == seen) (*job)(index);
    active_.fetch_sub(1);
  }
}

TileWorker::TileWorker(const DrawContext& c) : ctx(c), vm(*c.ps, c.numerics) {
  vm.SetConstants(c.constants);
  vm.SetSamplers(c.samplers);
  // the tile sets the varyings, vPos and vFace of every lane before each batch (ps_1_x: t# are registers the
  // program writes too, so they stay cleared)
  if (c.ps->version.major >= 2) {
    std::vector<std::pair<File, int>> in = {{File::Misc, 0}, {File::Misc, 1}};
    for (const Varying& v : *c.varyings) in.push_back({v.psFile, v.psIndex});
    vm.SetInputs(in);
  }
}
}  // namespace raster

}  // namespace hlslc::vm

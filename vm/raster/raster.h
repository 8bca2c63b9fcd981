// The rasterizer's internals, shared by vm/raster/pipeline.cpp (the draw: linking, vertex stage, threads),
// setup.cpp (clipping, projection, culling, triangle setup, binning into tiles) and tile.cpp (quads of a tile,
// the pixel shader over batches of 16 quads, depth test and colour writes). Not an API.
//
// Bit-identical for every thread count: the screen is cut into fixed tiles (kTile x kTile pixels); each tile is
// rasterised by one thread, its triangles in draw order, its quads batched in that order and flushed at the end
// of the tile, so which thread takes a tile changes nothing (not even the instruction count).
#pragma once
#include <array>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "vm/raster/pipeline.h"

namespace hlslc::vm::raster {

// Threads a target keeps for its draws (Scratch::pool), so that a threaded stage costs a wake-up, not a thread's
// start and join. Run(n, fn) calls fn(i) for i in [0, n) at once, fn(0) on the calling thread and the others on
// the pool's threads (started when first needed) as far as they wake before fn(0) returns (fn must hand out work
// items, not fixed shares: a pool thread that comes late skips the run), and returns when all that joined have
// returned. Between runs the threads spin for 50 us (the stages of one draw follow each other within
// microseconds), then sleep.
class ThreadPool {
 public:
  ThreadPool() = default;
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool();
  void Run(int n, const std::function<void(int)>& fn);
  // Wakes the pool's threads (if any) into their spin without work: a draw calls it first thing, so that threads
  // asleep since the last draw are awake when its first stage comes, tens of microseconds later.
  void Wake();

 private:
  void Worker(int index);
  std::mutex m_;
  std::condition_variable wake_;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* job_ = nullptr;
  int width_ = 0;                      // the run's n
  std::atomic<uint64_t> generation_{0};  // one per run
  std::atomic<uint64_t> open_{0};        // the run pool threads may still join (0: none)
  std::atomic<int> active_{0};           // pool threads inside fn
  bool quit_ = false;
};

// Runs fn(i) for i in [0, count) on `threads` threads of the pool (the calling thread one of them), items handed
// out in order through an atomic counter.
template <class F> void ParallelFor(ThreadPool& pool, int threads, size_t count, const F& fn) {
  if (threads <= 1 || count <= 1) {
    for (size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  std::atomic<size_t> next{0};
  pool.Run(int(std::min(size_t(threads), count)), [&](int) {
    for (size_t i = next++; i < count; i = next++) fn(i);
  });
}

constexpr int kTile = 64;  // pixels per tile side (even: quads never straddle tiles)

// A varying: where the vertex shader writes it and where the pixel shader reads it.
struct Varying {
  File vsFile;
  int vsIndex;
  File psFile;
  int psIndex;
  uint8_t psReads = 0xF;  // the components the pixel shader can read (the others are not interpolated)
};

// A triangle ready to rasterise: vertices a, b, c in clockwise screen order, edge functions in the exact form
// edge(p, q, x, y) = double(q.x - p.x) * (y - p.y) - double(q.y - p.y) * (x - p.x) for the edges (b, c), (c, a),
// (a, b), each evaluated from its lesser vertex and negated when the triangle walks it the other way (ex, ey then
// carry the sign; setup.cpp), and the pixel bounds (x0, y0 even).
struct SetupTri {
  float x[3], y[3], z[3], invW[3];
  uint32_t vary[3];  // offsets of the vertices' varyings (divided by w) from varyBase
  const float* varyBase = nullptr;  // Setup::vary, or the run's vary for a clipped polygon's triangles
  double area;
  double ex[3], ey[3], px[3], py[3];  // per edge: ±double(q.x - p.x), ±double(q.y - p.y), p.x, p.y (p the lesser)
  bool topLeft[3];
  int x0, x1, y0, y1;
  float face;  // vFace: +1 front (clockwise on screen), -1 back
};


// A run of primitives (2048 of them, setup.cpp kSetupRun; the last one fewer) set up by one thread, binned into the tiles by the
// same thread: the draw's triangles are the runs' in run order (draw order), and a tile rasterises run after run
// the triangles of each run that touch it, so nothing is joined or copied after the runs. The triangles of
// clipped polygons have their varyings in `vary`, the rest in Setup::vary (SetupTri::varyBase, set when the run
// is done).
struct SetupRun {
  std::vector<SetupTri> tris;
  std::vector<uint8_t> clippedTri;  // per triangle: its varyings are in this run's `vary`
  std::vector<float> vary;
  std::vector<float> clipScreen, poly;  // a clipped polygon's vertices (scratch)
  // the bins: the triangles (indices into tris, in draw order) that touch tile t are
  // binTris[binStart[t] .. binStart[t + 1])
  std::vector<uint32_t> binStart, binTris;
  uint64_t triangles = 0, culled = 0, clipped = 0;
  std::string error;
};

struct Setup {
  std::vector<SetupRun> runs;  // the triangles, in runs of primitives in draw order
  std::vector<float> vary;     // the projected vertices' varyings divided by w; stride = 4 * varyings per vertex
  std::vector<uint32_t> binSize;  // per tile: the triangles of every run that touch it
  int tilesX = 0, tilesY = 0;
};

// The clip-space vertices of the draw: position and varyings, stride 4 + 4 * varyings floats.
struct ClipVertices {
  std::vector<float> data;
  size_t stride = 0;
  size_t count = 0;
};

// What every tile needs, read-only while tiles are rasterised.
struct DrawContext {
  const Program* ps = nullptr;
  const Constants* constants = nullptr;
  const std::array<SamplerState, 16>* samplers = nullptr;
  Numerics numerics;
  const std::vector<Varying>* varyings = nullptr;
  const Setup* setup = nullptr;
  Target* target = nullptr;
  std::array<bool, 4> writesColor{};
  bool readsMisc = false;  // the pixel shader reads vPos or vFace (the tile sets them only then)
  // DrawOptions::clear: each tile starts from this colour and depth 1 instead of the target's pixels (null:
  // from the target's pixels)
  const std::array<float, 4>* clear = nullptr;
};

// A tile's depth and colour while one thread rasterises it (kept in Scratch, one per thread): quad (i, j) of the
// tile is quad i + j * kTile / 2; depth holds its four pixels (p = x + 2y, the batch's lane order), colour four
// rows of them, one per channel (the pixel shader's SoA layout). Written to the target when the tile is done.
struct TileBuffers {
  AlignedVector<float> depth = AlignedVector<float>(size_t(kTile) * kTile);
  AlignedVector<float> color = AlignedVector<float>(size_t(kTile) * kTile * 4);
};

// One thread's pixel stage: its own machine and statistics.
struct TileWorker {
  explicit TileWorker(const DrawContext& c);
  const DrawContext& ctx;
  TileBuffers* buffers = nullptr;
  Machine vm;
  DrawStats stats;
  std::string error;
  int failedTile = -1;
};


// What a draw keeps for the next one (Target::scratch): every buffer keeps its capacity.
struct Scratch {
  int threads = 1;  // the last draw's thread count: Target::Resize clears with as many
  ThreadPool pool;
  ClipVertices verts;
  std::vector<float> screen;  // the projected vertices: x, y, z, 1/w, then the varyings divided by w
  Setup setup;
  std::vector<int> tileOrder;
  std::vector<uint8_t> tileDone;  // per tile: its pixels are final (DrawOptions::clear: cleared at least)
  std::vector<std::unique_ptr<TileBuffers>> tileBuffers;  // one per thread
};

// Sizes Scratch::screen and Setup::vary for the draw's vertices (every float is then written by ProjectVertices).
void SizeProjection(const ClipVertices& verts, size_t varyings, Scratch& scratch);
// Projects vertices [first, last) (perspective divide and viewport) into Scratch::screen and their varyings into
// Setup::vary; the vertex stage calls it for each batch it shades, so the vertices are still in the cache.
void ProjectVertices(const ClipVertices& verts, size_t varyings, int width, int height, size_t first, size_t last,
                     Scratch& scratch);

// Clipping, culling and setup of every triangle of the projected vertices, and binning, in runs of primitives over
// `threads` threads (the result does not depend on the count); counts triangles, culled and clipped into
// `stats`. False with `error` for an index out of range.
bool SetupTriangles(const Mesh& mesh, const ClipVertices& verts, size_t varyings, Cull cull, int width, int height,
                    int threads, Scratch& scratch, DrawStats& stats, std::string& error);

// The tiles of a draw handed out to the threads: the indices (tile indices, as for Setup::binSize) in `order`, through an atomic
// counter. A tile that fails stops the tiles after it in tile order (failedTile: the first that failed).
struct TileSchedule {
  const std::vector<int>* order = nullptr;
  std::vector<uint8_t>* done = nullptr;  // set per tile when its pixels are written (Scratch::tileDone)
  std::atomic<int> next{0};
  std::atomic<int> failedTile{0};
};

// Rasterises and shades the tiles of the schedule until none is left; a failing tile sets worker.error and
// worker.failedTile and ends this worker's share.
void RasterTiles(TileWorker& worker, TileSchedule& schedule);

}  // namespace hlslc::vm::raster

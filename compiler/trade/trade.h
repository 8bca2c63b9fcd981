// hlslc trade: speed against accuracy of a scene's variants (docs/accuracy.md "Trade-offs"). Renders each variant,
// times its draw (median of several renders, the variants interleaved so machine noise hits all alike), counts
// its slots and texture fetches, and measures its image against the reference: the scene's reference variant
// rendered at precision `ref`. The same library serves `hlslc trade` and a playground's /api/trade.
#pragma once
#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compiler/scene/scene.h"
#include "vm/exec/numerics.h"

namespace hlslc::trade {

// Progress of a run: `done` of `total` renders (called after each).
using Progress = std::function<void(int done, int total)>;

struct Request {
  std::string scenePath;                 // Run(Request) loads it; Run(Scene, ...) ignores it
  std::vector<vm::Precision> precisions; // each variant without a precision of its own runs at each of these;
                                         // empty: scene variants as written, effect techniques x the four models
  std::vector<std::string> only;         // keep only these variant names (after expansion); empty: all
  int repeats = 5;                       // timed renders per variant (the median is reported), 1..1000
  std::optional<std::array<int, 2>> size;  // overrides the scene's image size
  bool keepErrorImages = false;          // VariantResult::errorImage (for Heatmaps)
  Progress progress;
};

// Image difference over RGB of the colour as an 8-bit UNORM target stores it: each channel clamped to [0, 1]
// (alpha does not count). A NaN channel counts as error 1 (unless the reference's is NaN too).
struct ErrorStats {
  double maxAbs = 0, meanAbs = 0, mse = 0;
  double psnrDb = 0;           // 10 log10(1 / mse); +infinity when the images are identical
  int64_t pixelsOff = 0;       // pixels where some channel differs by at least 1/255
  int64_t nonfinitePixels = 0; // pixels of the image (not the reference) with a NaN or infinite RGB channel
};
// `perPixel` (optional): the largest channel error of each pixel, width * height.
bool Compare(const vm::Target& reference, const vm::Target& image, ErrorStats& out, std::string& error,
             std::vector<float>* perPixel = nullptr);

struct VariantResult {
  std::string name;
  std::string what;          // "technique Phong", "ps.hlsl:PS", for the table
  std::string vsProfile, psProfile;
  vm::Numerics numerics;
  int vsSlots = 0, psSlots = 0, textureFetches = 0;  // checker counts (as `hlslc fit`), textures in both stages
  double frameMs = 0;        // median draw time
  double timeRatio = 1;      // frameMs / the cheapest variant's frameMs
  ErrorStats error;
  std::vector<float> errorImage;  // width * height, with Request::keepErrorImages
};

struct Report {
  std::string scene;
  std::string reference;     // the reference variant's name (rendered at precision ref, math exact)
  int width = 0, height = 0, repeats = 0;
  std::vector<VariantResult> variants;
  std::string diagnostics;   // compiler warnings, once per distinct text
};

// The variants a run renders: the scene's [[variants]] (or the effect's techniques), expanded over precisions.
bool ExpandVariants(const scene::Scene& sc, const Request& req, std::vector<scene::Variant>& out, std::string& error);
bool Run(const Request& req, Report& report, std::string& error);
bool Run(const scene::Scene& sc, const Request& req, Report& report, std::string& error);

// Output forms. JSON: a list with one object per variant (docs/accuracy.md lists the keys); an infinite PSNR is
// the string "inf" (JSON has no infinity), as `hlslc render --probe` writes infinities.
nlohmann::json ToJson(const Report& report);
std::string FormatTable(const Report& report);
// Error (mean absolute, log scale) against cost (time ratio, log scale); a mark and a label per variant, the
// Pareto front joined.
std::string PlotSvg(const Report& report);
// One false-colour PNG per variant (DIR/<variant>.png, names made file-safe); needs keepErrorImages.
bool Heatmaps(const Report& report, const std::string& dir, std::vector<std::pair<std::string, std::string>>& files,
              std::string& error);
// The colour of an error value in the heatmaps (docs/accuracy.md gives the scale).
std::array<float, 3> HeatColour(float error);

// --sweep NAME=LO..HI[:log]: one scene knob over a range, each precision model against ref at every step.
// Knobs: world_scale (the whole scene scaled: mesh, camera, near/far), world_offset (the object, through the
// WORLD semantic, and the camera moved together to (d, d, d): the same picture at large world coordinates),
// camera_distance (eye distance from the
// target), light_angle (degrees between the light and the direction to the camera, turned about the camera's up
// axis; 90 is grazing at the centre of the view; the light parameter is Sweep::light), or the name of a scene
// parameter ([params]) whose every value is set.
struct SweepRequest {
  std::string scenePath;
  std::string name;
  double lo = 0, hi = 1;
  bool log = false;
  int steps = 9;                          // 2..200
  std::string variant;                    // a [[variants]] name or a technique; default: the reference variant
  std::string light = "vecLightDir";      // the parameter light_angle sets
  std::vector<vm::Precision> precisions;  // default fp32, fp24, fp16, pp
  double threshold = 2.0 / 255;           // "the error grows": max abs error at or over this (the golden-image
                                          // tolerance: more than one 8-bit step)
  std::optional<std::array<int, 2>> size;
  Progress progress;
};

struct SweepCell {
  ErrorStats error;
  bool ok = true;        // false: the render failed (message in `failure`)
  std::string failure;
};

struct SweepReport {
  std::string scene, variant, name;
  bool log = false;
  double threshold = 0;
  std::vector<double> values;
  std::vector<vm::Precision> precisions;
  std::vector<std::vector<SweepCell>> cells;  // [value][precision]
  // Per precision: the values where the max error reaches the threshold / where NaN or inf appear.
  std::vector<std::vector<double>> over, nonfinite;
};

bool ParseSweep(const std::string& spec, SweepRequest& req, std::string& error);  // NAME=LO..HI[:log]
bool ApplyKnob(scene::Scene& sc, const std::string& name, double value, const std::string& light, std::string& error);
bool Sweep(const SweepRequest& req, SweepReport& report, std::string& error);
nlohmann::json ToJson(const SweepReport& report);
std::string FormatTable(const SweepReport& report);
std::string PlotSvg(const SweepReport& report);

}  // namespace hlslc::trade

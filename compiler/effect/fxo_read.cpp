// The fx_2_0 effect binary reader: every offset, count and length is checked against the data before it is
// used, so malformed input is an error message, never a crash or a huge allocation (docs/effects.md).
#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "compiler/effect/effect.h"
#include "compiler/effect/fxlc.h"
#include "compiler/effect/states.h"

namespace hlslc::effect {

namespace {

constexpr int kMaxTypeDepth = 16;       // struct in struct in ...
constexpr uint32_t kMaxValueDwords = 1u << 22;

class Reader {
 public:
  explicit Reader(std::span<const uint8_t> b) : b_(b) {}

  std::optional<Binary> Run(std::string& error) {
    Binary out;
    if (b_.size() < 8) return Fail(error, 0, "too short for an effect header (8 bytes)");
    if (U32(0) != kEffectTag) return Fail(error, 0, fmt::format("tag 0x{:08X} is not an fx_2_0 effect (0xFEFF0901)", U32(0)));
    out.unstructuredSize = U32(4);
    if (out.unstructuredSize % 4) return Fail(error, 4, "the unstructured data size is not a multiple of 4");
    if (out.unstructuredSize > b_.size() - 8) return Fail(error, 4, "the unstructured data size runs past the end");
    base_ = 8;
    poolEnd_ = 8 + size_t(out.unstructuredSize);
    pos_ = poolEnd_;
    uint32_t params = 0, techs = 0;
    if (!Next(params) || !Next(techs) || !Next(out.shaderCount) || !Next(out.objectCount)) return Fail(error);
    if (!Room(params, 16) || !Room(techs, 12)) return Fail(error);
    for (uint32_t i = 0; i < params; ++i) {
      Parameter p;
      uint32_t td = 0, val = 0, annos = 0;
      if (!Next(td) || !Next(val) || !Next(p.flags) || !Next(annos)) return Fail(error);
      if (!Typedef(td, p.type, 0) || !ValueAt(val, p.type, p.value, 0) || !Annotations(annos, p.annotations))
        return Fail(error);
      out.parameters.push_back(std::move(p));
    }
    for (uint32_t i = 0; i < techs; ++i) {
      Technique t;
      uint32_t name = 0, annos = 0, passes = 0;
      if (!Next(name) || !Next(annos) || !Next(passes) || !String(name, t.name)) return Fail(error);
      if (!Annotations(annos, t.annotations) || !Room(passes, 12)) return Fail(error);
      for (uint32_t k = 0; k < passes; ++k) {
        Pass p;
        uint32_t pname = 0, pannos = 0, states = 0;
        if (!Next(pname) || !Next(pannos) || !Next(states) || !String(pname, p.name)) return Fail(error);
        if (!Annotations(pannos, p.annotations) || !Room(states, 16)) return Fail(error);
        for (uint32_t s = 0; s < states; ++s) {
          State st;
          if (!StateRecord(st, 0)) return Fail(error);
          p.states.push_back(std::move(st));
        }
        t.passes.push_back(std::move(p));
      }
      out.techniques.push_back(std::move(t));
    }
    uint32_t objects = 0, resources = 0;
    if (!Next(objects) || !Next(resources) || !Room(objects, 8) || !Room(resources, 24)) return Fail(error);
    for (uint32_t i = 0; i < objects; ++i) {
      ObjectData o;
      if (!Next(o.id) || !Blob(o.bytes)) return Fail(error);
      if (o.id == 0 || o.id >= out.objectCount) {
        msg_ = fmt::format("object data names object {} of {}", o.id, out.objectCount);
        return Fail(error);
      }
      out.objectData.push_back(std::move(o));
    }
    for (uint32_t i = 0; i < resources; ++i) {
      Resource r;
      if (!Next(r.technique) || !Next(r.index) || !Next(r.element) || !Next(r.state) || !Next(r.usage) || !Blob(r.bytes))
        return Fail(error);
      if (!CheckResource(out, r)) return Fail(error);
      out.resources.push_back(std::move(r));
    }
    if (pos_ != b_.size()) {
      msg_ = fmt::format("{} bytes after the last resource", b_.size() - pos_);
      return Fail(error);
    }
    if (!CheckObjects(out)) return Fail(error);
    return out;
  }

 private:
  uint32_t U32(size_t at) const {
    uint32_t v;
    std::memcpy(&v, b_.data() + at, 4);
    return v;
  }

  std::optional<Binary> Fail(std::string& error, size_t at, const std::string& m) {
    error = fmt::format("offset 0x{:X}: {}", at, m);
    return std::nullopt;
  }
  std::optional<Binary> Fail(std::string& error) { return Fail(error, failAt_, msg_); }

  bool Bad(size_t at, std::string m) {
    failAt_ = at;
    msg_ = std::move(m);
    return false;
  }

  // The structured block, read in order.
  bool Next(uint32_t& v) {
    if (pos_ + 4 > b_.size()) return Bad(pos_, "unexpected end of the effect data");
    v = U32(pos_);
    pos_ += 4;
    return true;
  }
  // `count` records of at least `minBytes` each must fit in what is left (no huge reservations).
  bool Room(uint32_t count, size_t minBytes) {
    if (uint64_t(count) * minBytes > b_.size() - std::min(pos_, b_.size()))
      return Bad(pos_, fmt::format("a count of {} does not fit in the {} bytes left", count, b_.size() - pos_));
    return true;
  }
  bool Blob(std::string& bytes) {
    uint32_t n = 0;
    if (!Next(n)) return false;
    size_t padded = (size_t(n) + 3) & ~size_t(3);
    if (padded > b_.size() - pos_) return Bad(pos_ - 4, fmt::format("a data size of {} runs past the end", n));
    bytes.assign(reinterpret_cast<const char*>(b_.data() + pos_), n);
    pos_ += padded;
    return true;
  }

  // An offset into the unstructured block with `bytes` readable from it.
  bool PoolAt(uint32_t off, size_t bytes, size_t& abs) {
    if (off % 4) return Bad(pos_, fmt::format("offset 0x{:X} into the unstructured data is not 4-aligned", off));
    if (size_t(off) + bytes > poolEnd_ - base_)
      return Bad(pos_, fmt::format("offset 0x{:X} (+{} bytes) is past the unstructured data (0x{:X} bytes)", off, bytes,
                                   poolEnd_ - base_));
    abs = base_ + off;
    return true;
  }
  bool String(uint32_t off, std::string& s) {
    s.clear();
    if (off == 0) return true;
    size_t at = 0;
    if (!PoolAt(off, 4, at)) return false;
    uint32_t n = U32(at);
    if (n == 0) return true;
    if (!PoolAt(off, 4 + size_t(n), at)) return false;
    if (b_[at + 4 + n - 1] != 0) return Bad(at, "a string without its terminating NUL");
    s.assign(reinterpret_cast<const char*>(b_.data() + at + 4), n - 1);
    if (s.find('\0') != std::string::npos) return Bad(at, "a string with a NUL inside");
    return true;
  }

  // A typedef at `off` (pool offset); `cursor` advances past it (member typedefs are inline).
  bool TypedefAt(size_t& cursor, TypeDesc& t, int depth) {
    if (depth > kMaxTypeDepth) return Bad(cursor, "structs nested deeper than 16 levels");
    size_t at = 0;
    if (!PoolAt(uint32_t(cursor), 20, at)) return false;
    t.type = U32(at);
    t.cls = U32(at + 4);
    uint32_t name = U32(at + 8), sem = U32(at + 12);
    t.elements = U32(at + 16);
    cursor += 20;
    if (!String(name, t.name) || !String(sem, t.semantic)) return false;
    if (t.cls > kClassStruct) return Bad(at, fmt::format("parameter class {} (at most 5)", t.cls));
    if (t.type > kTypeVertexShader) return Bad(at, fmt::format("parameter type {} (at most 16)", t.type));
    switch (t.cls) {
      case kClassScalar:
      case kClassVector:
      case kClassMatrixRows:
      case kClassMatrixColumns: {
        if (!PoolAt(uint32_t(cursor), 8, at)) return false;
        uint32_t a = U32(at), b = U32(at + 4);
        cursor += 8;
        if (t.cls == kClassVector) t.columns = a, t.rows = b;
        else t.rows = a, t.columns = b;
        if (t.rows < 1 || t.rows > 4 || t.columns < 1 || t.columns > 4)
          return Bad(at, fmt::format("{} rows and {} columns (1 to 4 each)", t.rows, t.columns));
        if (t.type < kTypeBool || t.type > kTypeFloat) return Bad(at, fmt::format("a numeric class with type {}", t.type));
        break;
      }
      case kClassStruct: {
        if (!PoolAt(uint32_t(cursor), 4, at)) return false;
        uint32_t n = U32(at);
        cursor += 4;
        if (uint64_t(n) * 20 > poolEnd_ - base_) return Bad(at, fmt::format("{} struct members", n));
        for (uint32_t i = 0; i < n; ++i) {
          TypeDesc m;
          if (!TypedefAt(cursor, m, depth + 1)) return false;
          t.members.push_back(std::move(m));
        }
        break;
      }
      default:
        if (t.type < kTypeString) return Bad(at, fmt::format("an object class with type {}", t.type));
        break;
    }
    return true;
  }
  bool Typedef(uint32_t off, TypeDesc& t, int depth) {
    size_t cursor = off;
    if (off == 0) return Bad(pos_, "a typedef at offset 0");
    return TypedefAt(cursor, t, depth);
  }

  // The dwords a value of `t` occupies (numeric and struct values), saturating.
  static uint64_t NumericDwords(const TypeDesc& t) {
    uint64_t one = 0;
    if (t.cls == kClassStruct)
      for (const TypeDesc& m : t.members) one += NumericDwords(m);
    else
      one = uint64_t(t.rows) * t.columns;
    return std::min<uint64_t>(one * std::max<uint64_t>(1, t.elements), uint64_t(1) << 40);
  }

  bool ValueAt(uint32_t off, const TypeDesc& t, Value& v, int depth) {
    size_t at = 0;
    if (t.cls != kClassObject) {
      uint64_t n = NumericDwords(t);
      if (n > kMaxValueDwords) return Bad(pos_, fmt::format("a value of {} dwords", n));
      if (n == 0) return true;
      if (!PoolAt(off, size_t(n) * 4, at)) return false;
      v.dwords.resize(size_t(n));
      std::memcpy(v.dwords.data(), b_.data() + at, size_t(n) * 4);
      return true;
    }
    if (t.type >= kTypeSampler && t.type <= kTypeSamplerCube) {
      if (t.elements) return Bad(pos_, "an array of samplers (hlslc reads single samplers)");
      if (depth > 0) return Bad(pos_, "a sampler inside a sampler state");
      if (!PoolAt(off, 4, at)) return false;
      uint32_t n = U32(at);
      if (uint64_t(n) * 16 > poolEnd_ - at) return Bad(at, fmt::format("{} sampler states", n));
      size_t saved = pos_;
      pos_ = at + 4;  // the sampler's states are records like a pass's, read from the unstructured data
      size_t savedEnd = limit_;
      limit_ = poolEnd_;
      for (uint32_t i = 0; i < n; ++i) {
        State st;
        if (!StateRecordInPool(st, depth + 1)) return false;
        v.samplerStates.push_back(std::move(st));
      }
      pos_ = saved;
      limit_ = savedEnd;
      return true;
    }
    uint32_t n = std::max(1u, t.elements);
    if (n > kMaxValueDwords) return Bad(pos_, fmt::format("{} object elements", n));
    if (!PoolAt(off, size_t(n) * 4, at)) return false;
    for (uint32_t i = 0; i < n; ++i) v.objects.push_back(U32(at + 4 * i));
    return true;
  }

  bool Annotations(uint32_t count, std::vector<Annotation>& out) {
    if (!Room(count, 8)) return false;
    for (uint32_t i = 0; i < count; ++i) {
      Annotation a;
      uint32_t td = 0, val = 0;
      if (!Next(td) || !Next(val) || !Typedef(td, a.type, 0) || !ValueAt(val, a.type, a.value, 1)) return false;
      if (a.type.type >= kTypeSampler && a.type.type <= kTypeSamplerCube) return Bad(pos_, "a sampler annotation");
      out.push_back(std::move(a));
    }
    return true;
  }

  bool StateFields(uint32_t op, uint32_t index, uint32_t td, uint32_t val, State& st, int depth) {
    st.operation = op;
    st.index = index;
    if (!StateByOp(op)) return Bad(pos_, fmt::format("state operation {} (the table has 0 to {})", op, kStateCount - 1));
    return Typedef(td, st.type, 0) && ValueAt(val, st.type, st.value, depth);
  }
  bool StateRecord(State& st, int depth) {
    uint32_t op = 0, index = 0, td = 0, val = 0;
    if (!Next(op) || !Next(index) || !Next(td) || !Next(val)) return false;
    return StateFields(op, index, td, val, st, depth);
  }
  bool StateRecordInPool(State& st, int depth) {
    if (pos_ + 16 > limit_) return Bad(pos_, "a sampler state past the unstructured data");
    uint32_t op = U32(pos_), index = U32(pos_ + 4), td = U32(pos_ + 8), val = U32(pos_ + 12);
    pos_ += 16;
    return StateFields(op, index, td, val, st, depth);
  }

  bool CheckResource(const Binary& b, const Resource& r) {
    const State* st = nullptr;
    if (r.technique == kNoTechnique) {
      if (r.index >= b.parameters.size())
        return Bad(pos_, fmt::format("a resource for parameter {} of {}", r.index, b.parameters.size()));
      const Parameter& p = b.parameters[r.index];
      if (r.state >= p.value.samplerStates.size())
        return Bad(pos_, fmt::format("a resource for state {} of parameter '{}' ({} sampler states)", r.state,
                                     p.type.name, p.value.samplerStates.size()));
      st = &p.value.samplerStates[r.state];
    } else {
      if (r.technique >= b.techniques.size())
        return Bad(pos_, fmt::format("a resource for technique {} of {}", r.technique, b.techniques.size()));
      const Technique& t = b.techniques[r.technique];
      if (r.index >= t.passes.size())
        return Bad(pos_, fmt::format("a resource for pass {} of {}", r.index, t.passes.size()));
      if (r.state >= t.passes[r.index].states.size())
        return Bad(pos_, fmt::format("a resource for state {} of {}", r.state, t.passes[r.index].states.size()));
      st = &t.passes[r.index].states[r.state];
    }
    if (r.usage > 2) return Bad(pos_, fmt::format("resource usage {} (0 to 2)", r.usage));
    uint32_t type = st->type.type;
    bool numeric = st->type.cls <= kClassMatrixColumns && (type == kTypeBool || type == kTypeInt || type == kTypeFloat);
    bool sampler = st->type.cls == kClassObject && type >= kTypeSampler && type <= kTypeSamplerCube;
    if (r.usage == 0 && numeric) {  // an expression (FXLC code) computing the state's value
      if (r.bytes.empty() || r.bytes.size() % 4) return Bad(pos_, "an expression that is not whole dwords");
      std::vector<uint32_t> w(r.bytes.size() / 4);
      std::memcpy(w.data(), r.bytes.data(), r.bytes.size());
      std::string why;
      if (!DisassembleExpression(w, why)) return Bad(pos_, "an expression: " + why);
      return true;
    }
    if (!(r.usage == 1 && (numeric || sampler)) && st->value.objects.empty())
      return Bad(pos_, "a resource for a state whose value is not an object");
    if (r.usage == 1 && (r.bytes.empty() || r.bytes.back() != '\0'))
      return Bad(pos_, "a parameter name without its NUL");
    return true;
  }

  // Every object id a value holds is below the object count and not 0.
  bool CheckValueObjects(const Value& v, uint32_t count) {
    for (uint32_t id : v.objects)
      if (id == 0 || id >= count) return Bad(poolEnd_, fmt::format("object id {} (the effect has {})", id, count));
    for (const State& s : v.samplerStates)
      if (!CheckValueObjects(s.value, count)) return false;
    return true;
  }
  bool CheckObjects(const Binary& b) {
    for (const Parameter& p : b.parameters) {
      if (!CheckValueObjects(p.value, b.objectCount)) return false;
      for (const Annotation& a : p.annotations)
        if (!CheckValueObjects(a.value, b.objectCount)) return false;
    }
    for (const Technique& t : b.techniques) {
      for (const Annotation& a : t.annotations)
        if (!CheckValueObjects(a.value, b.objectCount)) return false;
      for (const Pass& p : t.passes) {
        for (const Annotation& a : p.annotations)
          if (!CheckValueObjects(a.value, b.objectCount)) return false;
        for (const State& s : p.states)
          if (!CheckValueObjects(s.value, b.objectCount)) return false;
      }
    }
    return true;
  }

  std::span<const uint8_t> b_;
  size_t base_ = 8, poolEnd_ = 8, pos_ = 0, limit_ = 0;
  size_t failAt_ = 0;
  std::string msg_;
};

}  // namespace

bool IsEffectBinary(std::span<const uint8_t> bytes) {
  if (bytes.size() < 4) return false;
  uint32_t v;
  std::memcpy(&v, bytes.data(), 4);
  return v == kEffectTag;
}

std::optional<Binary> ReadEffect(std::span<const uint8_t> bytes, std::string& error) {
  Reader r(bytes);
  return r.Run(error);
}

const std::string* StateData(const Binary& b, uint32_t technique, uint32_t pass, uint32_t state) {
  for (const Resource& r : b.resources)
    if (r.technique == technique && r.index == pass && r.state == state) return &r.bytes;
  return nullptr;
}

}  // namespace hlslc::effect

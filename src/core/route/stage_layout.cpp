#include "core/route/stage_layout.h"

#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace meihua {
namespace {

constexpr float kRadius = 0.15f;

std::optional<int> parse_int(std::string_view s) {
  int v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

Pole pole(int id, float x, float z, float height) {
  Pole p;
  p.id = id;
  p.ground = {x, z};
  p.height = std::clamp(height, kStageMinHeight, kStageMaxHeight);
  p.radius = kRadius;
  return p;
}

// Uniform in [0, 1) from 24 bits of the generator (the same sequence on every platform).
float uniform(std::mt19937& rng) { return static_cast<float>(rng() >> 8) * (1.0f / 16777216.0f); }
float uniform(std::mt19937& rng, float lo, float hi) { return lo + (hi - lo) * uniform(rng); }

// A line along -X, 0.75 m apart, tops rising gently and falling again.
std::vector<Pole> line(int n) {
  std::vector<Pole> out;
  for (int i = 0; i < n; ++i) {
    const float x = 0.375f * static_cast<float>(n - 1) - 0.75f * static_cast<float>(i);
    out.push_back(pole(i, x, 0.0f, 1.2f + 0.05f * static_cast<float>(i % 6 <= 3 ? i % 6 : 6 - i % 6)));
  }
  return out;
}

// Rows along +Z (0.75 m apart), columns along -X (0.7 m apart); each row 0.08 m higher.
std::vector<Pole> grid(int rows, int cols) {
  std::vector<Pole> out;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const float x = 0.35f * static_cast<float>(cols - 1) - 0.7f * static_cast<float>(c);
      const float h = 1.2f + 0.08f * static_cast<float>(r % 17);
      out.push_back(pole(r * cols + c, x, 0.75f * static_cast<float>(r), h));
    }
  }
  return out;
}

// A jittered square: cells 0.85 m wide filled row by row, each pole within 0.2 m of its
// cell's centre (so neighbours stay 0.45-1.25 m apart and discs never touch), each top
// within 0.2 m of the mean of the poles before it and beside it.
std::vector<Pole> random_stage(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  const int side = std::max(2, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)))));
  constexpr float cell = 0.85f, jitter = 0.2f;
  std::vector<Pole> out;
  std::vector<float> heights(static_cast<size_t>(side) * static_cast<size_t>(side + 1), 0.0f);
  for (int i = 0; i < n; ++i) {
    const int r = i / side, c = i % side;
    float x = 0.5f * cell * static_cast<float>(side - 1) - cell * static_cast<float>(c);
    float z = cell * static_cast<float>(r);
    float h = 0.0f;
    if (i < 2) {
      // The start pair: side by side, level, a comfortable stance apart.
      x = i == 0 ? 0.35f : -0.35f;
      x += 0.5f * cell * static_cast<float>(side - 1) - 0.5f * cell;
      h = uniform(rng, 1.2f, 1.5f);
      if (i == 1) h = out[0].height;
    } else {
      x += uniform(rng, -jitter, jitter);
      z += uniform(rng, -jitter, jitter);
      float sum = 0.0f;
      int count = 0;
      if (c > 0) sum += heights[static_cast<size_t>(i - 1)], ++count;
      if (r > 0) sum += heights[static_cast<size_t>(i - side)], ++count;
      const float base = count ? sum / static_cast<float>(count) : 1.5f;
      h = std::clamp(base + uniform(rng, -0.2f, 0.2f), kStageMinHeight, kStageMaxHeight);
    }
    h = std::round(h * 100.0f) / 100.0f;  // centimetres: readable files
    x = std::round(x * 1000.0f) / 1000.0f;
    z = std::round(z * 1000.0f) / 1000.0f;
    heights[static_cast<size_t>(i)] = h;
    out.push_back(pole(i, x, z, h));
  }
  return out;
}

}  // namespace

std::optional<Error> parse_stage_layout(std::string_view text, StageLayoutSpec* out) {
  const std::string what = "layout " + std::string(text) + ": ";
  StageLayoutSpec spec;
  const size_t colon = text.find(':');
  const std::string_view kind = text.substr(0, colon);
  const std::string_view arg = colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1);
  if (kind == "competition") {
    if (colon != std::string_view::npos) return what + "competition takes no size";
    spec.kind = StageLayoutSpec::Kind::competition;
  } else if (kind == "line" || kind == "random") {
    spec.kind = kind == "line" ? StageLayoutSpec::Kind::line : StageLayoutSpec::Kind::random;
    const auto n = parse_int(arg);
    if (!n) return what + "expected " + std::string(kind) + ":N with N a whole number of poles";
    if (*n < 2 || *n > kStageMaxPoles) {
      return what + "a " + std::string(kind) + " stage needs 2 to " + std::to_string(kStageMaxPoles) + " poles";
    }
    spec.count = *n;
  } else if (kind == "grid") {
    spec.kind = StageLayoutSpec::Kind::grid;
    const size_t x = arg.find('x');
    const auto r = x == std::string_view::npos ? std::nullopt : parse_int(arg.substr(0, x));
    const auto c = x == std::string_view::npos ? std::nullopt : parse_int(arg.substr(x + 1));
    if (!r || !c) return what + "expected grid:RxC (rows x columns, e.g. grid:3x4)";
    if (*r < 1 || *c < 1 || *r > kStageMaxPoles || *c > kStageMaxPoles || *r * *c < 2 ||
        *r * *c > kStageMaxPoles) {
      return what + "a grid needs 1 or more rows and columns, 2 to " + std::to_string(kStageMaxPoles) + " poles in all";
    }
    if (*c < 2) return what + "a grid needs at least 2 columns (the start poles stand side by side)";
    spec.rows = *r;
    spec.cols = *c;
  } else {
    return what + "unknown layout (known: competition, line:N, grid:RxC, random:N)";
  }
  *out = spec;
  return std::nullopt;
}

std::string format_stage_layout(const StageLayoutSpec& spec) {
  switch (spec.kind) {
    case StageLayoutSpec::Kind::competition: return "competition";
    case StageLayoutSpec::Kind::line: return "line:" + std::to_string(spec.count);
    case StageLayoutSpec::Kind::grid: return "grid:" + std::to_string(spec.rows) + "x" + std::to_string(spec.cols);
    case StageLayoutSpec::Kind::random:
      return "random:" + std::to_string(spec.count) + " (seed " + std::to_string(spec.seed) + ")";
  }
  return "?";
}

std::vector<Pole> make_stage_layout(const StageLayoutSpec& spec) {
  switch (spec.kind) {
    case StageLayoutSpec::Kind::competition: {
      return make_demo_routine().poles;  // the demo's stage, ids as in the demo
    }
    case StageLayoutSpec::Kind::line: return line(spec.count);
    case StageLayoutSpec::Kind::grid: return grid(spec.rows, spec.cols);
    case StageLayoutSpec::Kind::random: return random_stage(spec.count, spec.seed);
  }
  return {};
}

std::optional<Error> check_stage_rules(std::span<const Pole> poles) {
  char buf[256];
  for (const Pole& p : poles) {
    if (!(p.height >= kStageMinHeight - 1e-4f && p.height <= kStageMaxHeight + 1e-4f)) {
      std::snprintf(buf, sizeof buf, "pole %d: top at %.2f m (a real stage keeps them %.1f-%.1f m)", p.id, p.height,
                    kStageMinHeight, kStageMaxHeight);
      return std::string(buf);
    }
  }
  if (poles.size() < 2) return std::nullopt;
  // Poles sorted by x: a sweep finds every pair closer than the largest distance checked.
  std::vector<size_t> order(poles.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return poles[a].ground.x < poles[b].ground.x; });
  std::vector<float> nearest(poles.size(), INFINITY);
  for (size_t a = 0; a < order.size(); ++a) {
    const Pole& p = poles[order[a]];
    for (size_t b = a + 1; b < order.size(); ++b) {
      const Pole& q = poles[order[b]];
      if (q.ground.x - p.ground.x > kStageMaxNeighbour + 1.0f) break;
      const float d = glm::length(p.ground - q.ground);
      if (d <= p.radius + q.radius) {
        std::snprintf(buf, sizeof buf, "poles %d and %d: top discs overlap (%.2f m apart, radii %.2f m + %.2f m)",
                      p.id, q.id, d, p.radius, q.radius);
        return std::string(buf);
      }
      nearest[order[a]] = std::min(nearest[order[a]], d);
      nearest[order[b]] = std::min(nearest[order[b]], d);
    }
  }
  for (size_t i = 0; i < poles.size(); ++i) {
    if (nearest[i] < kStageMinNeighbour - 1e-4f || nearest[i] > kStageMaxNeighbour + 1e-4f) {
      if (std::isinf(nearest[i])) {
        std::snprintf(buf, sizeof buf, "pole %d: no neighbour within %.1f m", poles[i].id, kStageMaxNeighbour);
      } else {
        std::snprintf(buf, sizeof buf, "pole %d: nearest neighbour %.2f m away (a real stage keeps %.1f-%.1f m)",
                      poles[i].id, nearest[i], kStageMinNeighbour, kStageMaxNeighbour);
      }
      return std::string(buf);
    }
  }
  return std::nullopt;
}

Performance make_new_performance(std::vector<Pole> poles, std::string name) {
  if (poles.empty()) throw std::invalid_argument("a new performance needs at least one pole");
  Performance p;
  p.name = std::move(name);
  p.poles = std::move(poles);
  // Facing +Z the left foot is on +X: of the first two poles, the one further along +X.
  const Pole& a = p.poles[0];
  const Pole& b = p.poles.size() > 1 ? p.poles[1] : p.poles[0];
  const bool a_left = a.ground.x >= b.ground.x;
  p.start_left_pole = a_left ? a.id : b.id;
  p.start_right_pole = a_left ? b.id : a.id;
  // Facing square to the start pair, left foot on the left.
  const Pole& l = *p.find_pole(p.start_left_pole);
  const Pole& r = *p.find_pole(p.start_right_pole);
  const glm::vec2 d = l.ground - r.ground;
  p.start_yaw = glm::length(d) > 0.2f ? std::atan2(-d.y, d.x) : 0.0f;
  if (auto err = generate_timeline(p)) throw std::invalid_argument(err->message);
  return p;
}

}  // namespace meihua

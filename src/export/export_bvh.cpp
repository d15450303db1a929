#include "export/export_bvh.h"

#include "core/anim/sampler.h"
#include "core/io/file_io.h"
#include "export/export_file.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string_view>

namespace meihua {
namespace {

constexpr double kPiD = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPiD;

struct Euler {
  double z = 0.0, x = 0.0, y = 0.0;  // radians
};

// R = Rz(z) Rx(x) Ry(y) of a rotation matrix (rows r, columns c as m[r][c]).
// Row 2 is (-cos x sin y, sin x, cos x cos y); column 1 is (-sin z cos x, cos z cos x, sin x).
Euler zxy_from_quat(const glm::dquat& q, const Euler& previous) {
  const glm::dmat3 g = glm::mat3_cast(glm::normalize(q));  // g[col][row]
  auto m = [&](int r, int c) { return g[c][r]; };
  Euler e;
  // atan2 rather than asin: well conditioned near x = +-90 degrees too.
  const double cos_x = std::hypot(m(0, 1), m(1, 1));
  e.x = std::atan2(m(2, 1), cos_x);
  if (cos_x > 1e-9) {
    e.z = std::atan2(-m(0, 1), m(1, 1));
    e.y = std::atan2(-m(2, 0), m(2, 2));
  } else {
    // Gimbal lock: only z + y (x = +90) or z - y (x = -90) is defined; keep y.
    e.y = previous.y;
    const double s = std::atan2(m(1, 0), m(0, 0));
    e.z = m(2, 1) > 0.0 ? s - e.y : s + e.y;
  }
  // The same rotation as (z + pi, pi - x, y + pi); take whichever, unwrapped by whole
  // turns, lies nearer the previous frame.
  auto unwrap = [](double a, double ref) { return a + kTwoPi * std::round((ref - a) / kTwoPi); };
  Euler a{unwrap(e.z, previous.z), unwrap(e.x, previous.x), unwrap(e.y, previous.y)};
  Euler b{unwrap(e.z + kPiD, previous.z), unwrap(kPiD - e.x, previous.x), unwrap(e.y + kPiD, previous.y)};
  auto dist = [&](const Euler& c) {
    return std::fabs(c.z - previous.z) + std::fabs(c.x - previous.x) + std::fabs(c.y - previous.y);
  };
  return dist(b) < dist(a) ? b : a;
}

glm::dquat quat_from_zxy(const Euler& e) {
  return glm::angleAxis(e.z, glm::dvec3(0, 0, 1)) * glm::angleAxis(e.x, glm::dvec3(1, 0, 0)) *
         glm::angleAxis(e.y, glm::dvec3(0, 1, 0));
}

// A number as written, and the value it reads back as.
double put(std::string& out, double v, int decimals) {
  char buf[48];
  const int n = std::snprintf(buf, sizeof buf, "%.*f", decimals, std::fabs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v);
  out.append(buf, static_cast<size_t>(n));
  return std::strtod(buf, nullptr);
}

void end_site(std::string& out, const std::string& indent, const glm::dvec3& offset, double scale) {
  out += indent + "End Site\n" + indent + "{\n" + indent + "\tOFFSET ";
  put(out, offset.x * scale, 6);
  out += ' ';
  put(out, offset.y * scale, 6);
  out += ' ';
  put(out, offset.z * scale, 6);
  out += '\n' + indent + "}\n";
}

}  // namespace

// The BVH text, handed to `sink` in pieces of about a megabyte (so an export of a day's
// motion holds one piece, not the whole file); a sink's error stops it.
using BvhSink = std::function<std::optional<Error>(std::string_view)>;
std::optional<Error> stream_bvh(const Performance& performance, const BvhExportOptions& o, const BvhSink& sink,
                                BvhExportReport* report_out) {
  if (!(o.fps > 0.0 && o.fps <= 1000.0)) return "the frame rate must be in (0, 1000] frames per second";
  const double end = o.end < 0.0 ? performance.timeline.duration() : o.end;
  if (!(o.start >= 0.0) || !(end >= o.start) || !std::isfinite(end)) return "the time range to export is empty or invalid";
  const Skeleton skeleton;
  const double scale = o.centimetres ? 100.0 : 1.0;
  const int decimals = o.centimetres ? 4 : 6;  // a micrometre either way
  const auto parents = skeleton.parents();
  const auto bind = skeleton.bind_local();
  const float h = skeleton.proportions().height;

  // Depth-first order (children in index order): the order of the MOTION columns.
  std::vector<int> order;
  std::array<std::vector<int>, kJointCount> children;
  for (int j = 1; j < kJointCount; ++j) children[static_cast<size_t>(parents[static_cast<size_t>(j)])].push_back(j);

  std::string out;
  out.reserve(1 << 20);
  out += "HIERARCHY\n";
  auto write_joint = [&](auto&& self, int j, int depth) -> void {
    const std::string indent(static_cast<size_t>(depth), '\t');
    order.push_back(j);
    out += indent + (j == joint::pelvis ? "ROOT " : "JOINT ") + std::string(joint_name(j)) + "\n" + indent + "{\n";
    const glm::dvec3 off = j == joint::pelvis ? glm::dvec3(0.0) : glm::dvec3(bind[static_cast<size_t>(j)].translation);
    out += indent + "\tOFFSET ";
    put(out, off.x * scale, 6);
    out += ' ';
    put(out, off.y * scale, 6);
    out += ' ';
    put(out, off.z * scale, 6);
    out += '\n';
    out += indent + (j == joint::pelvis ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                        : "\tCHANNELS 3 Zrotation Xrotation Yrotation\n");
    const auto& kids = children[static_cast<size_t>(j)];
    if (kids.empty()) {
      glm::dvec3 tip(0.0);
      if (j == joint::head) tip = {0.0, 0.12 * h, 0.0};
      if (j == joint::left_wrist) tip = {0.09 * h, 0.0, 0.0};
      if (j == joint::right_wrist) tip = {-0.09 * h, 0.0, 0.0};
      if (j == joint::left_toe || j == joint::right_toe) tip = {0.0, 0.0, 0.05 * h};
      end_site(out, indent + "\t", tip, scale);
    }
    for (int k : kids) self(self, k, depth + 1);
    out += indent + "}\n";
  };
  write_joint(write_joint, joint::pelvis, 0);

  const int frames = frame_count(end - o.start, o.fps);
  constexpr int kMaxFrames = kMaxBvhFrames;
  if (frames <= 0 || frames > kMaxFrames) {
    return "the range has " + std::to_string(frames) + " frames at this rate; a BVH export writes at most " +
           std::to_string(kMaxFrames) + " (lower --fps or export part of it with --frames)";
  }
  char head[96];
  std::snprintf(head, sizeof head, "MOTION\nFrames: %d\nFrame Time: %.8f\n", frames, 1.0 / o.fps);
  out += head;

  BvhExportReport report;
  report.frames = frames;
  constexpr size_t kPiece = 1 << 20;
  auto hand_over = [&]() -> std::optional<Error> {
    report.bytes += out.size();
    auto e = sink(out);
    out.clear();
    return e;
  };
  PoseSample pose;
  SamplePoseJob job{&performance, &skeleton, 0.0, true, &pose};
  std::array<Euler, kJointCount> previous{};
  std::array<glm::dmat4, kJointCount> rebuilt;
  for (int f = 0; f < frames; ++f) {
    job.time = o.start + f / o.fps;
    job.run();
    for (size_t k = 0; k < order.size(); ++k) {
      const int j = order[k];
      const size_t js = static_cast<size_t>(j);
      glm::dvec3 written_pos(0.0);
      if (j == joint::pelvis) {
        const glm::dvec3 p = glm::dvec3(pose.local[js].translation) * scale;
        written_pos.x = put(out, p.x, decimals);
        out += ' ';
        written_pos.y = put(out, p.y, decimals);
        out += ' ';
        written_pos.z = put(out, p.z, decimals);
        out += ' ';
      }
      const Euler e = zxy_from_quat(glm::dquat(pose.local[js].rotation), previous[js]);
      previous[js] = e;
      Euler w;
      w.z = put(out, e.z * 180.0 / kPiD, 6) * kPiD / 180.0;
      out += ' ';
      w.x = put(out, e.x * 180.0 / kPiD, 6) * kPiD / 180.0;
      out += ' ';
      w.y = put(out, e.y * 180.0 / kPiD, 6) * kPiD / 180.0;
      out += k + 1 < order.size() ? ' ' : '\n';
      // What a reader rebuilds from the numbers as written.
      const glm::dmat4 r = glm::mat4_cast(quat_from_zxy(w));
      if (j == joint::pelvis) {
        rebuilt[js] = glm::translate(glm::dmat4(1.0), written_pos / scale) * r;
      } else {
        const glm::dvec3 off = glm::dvec3(bind[js].translation);
        rebuilt[js] = rebuilt[static_cast<size_t>(parents[js])] * glm::translate(glm::dmat4(1.0), off) * r;
      }
      const double err = glm::length(glm::dvec3(rebuilt[js][3]) - glm::dvec3(glm::vec3(pose.model[js][3])));
      if (err > report.max_error) {
        report.max_error = err;
        report.max_error_time = f / o.fps;
        report.max_error_joint = j;
      }
    }
    if (o.progress && f % 64 == 0) o.progress(static_cast<double>(f) / frames);
    if (out.size() >= kPiece) {
      if (auto e = hand_over()) return e;
    }
  }
  if (auto e = hand_over()) return e;
  if (o.progress) o.progress(1.0);
  if (report_out) *report_out = report;
  return std::nullopt;
}

std::optional<Error> build_bvh(const Performance& performance, const BvhExportOptions& o, std::string& text,
                               BvhExportReport* report) {
  std::string all;
  auto e = stream_bvh(performance, o, [&](std::string_view piece) -> std::optional<Error> {
    all.append(piece);
    return std::nullopt;
  }, report);
  if (!e) text = std::move(all);
  return e;
}

std::optional<Error> export_bvh(const Performance& performance, const std::string& path,
                                      const BvhExportOptions& options, BvhExportReport* report) {
  // Streamed into the file being saved (core/io/file_io.h): the text is never held whole.
  AtomicFile file;
  if (auto e = file.open(path)) return e;
  if (auto e = stream_bvh(performance, options, [&](std::string_view piece) { return file.write(piece); }, report)) {
    return e;
  }
  return file.commit();
}

}  // namespace meihua

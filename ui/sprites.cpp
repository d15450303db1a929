#include "ui/sprites.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace meihua::ui {
namespace {

struct MarkerShape {
  bool diamond;    // else a disc
  float half;      // logical half size of the shape (diamond: |x|+|y| = half; disc: radius)
  float outline;   // logical outline thickness, centred on the edge (0: none)
  ImU32 outline_color;
};

MarkerShape shape_of(Marker m) {
  switch (m) {
    case Marker::diamond: return {true, kDiamondHalf, 1.0f, IM_COL32(15, 15, 18, 255)};
    case Marker::diamond_selected: return {true, kDiamondHalf + 1.0f, 1.0f, IM_COL32(255, 160, 40, 255)};
    case Marker::dot: return {false, kDotRadius, 0.0f, 0};
    case Marker::dot_selected: return {false, kDotRadius + 1.0f, 0.0f, 0};
  }
  return {false, 1.0f, 0.0f, 0};
}

// The sprite covers the shape plus a margin for the outline and the anti-aliasing.
float extent_of(const MarkerShape& s) { return s.half + 0.5f * s.outline + 1.0f; }

struct SpriteRect {
  int id = -1;
  float scale = 1.0f;
};
std::array<SpriteRect, kMarkerCount> g_rects;

// Signed distance outside the shape's edge, logical units (negative inside).
float edge_distance(const MarkerShape& s, ImVec2 p) {
  if (s.diamond) return (std::abs(p.x) + std::abs(p.y) - s.half) * 0.70710678f;
  return std::sqrt(p.x * p.x + p.y * p.y) - s.half;
}

}  // namespace

void add_marker_sprites(float scale) {
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  for (int i = 0; i < kMarkerCount; ++i) {
    const float extent = extent_of(shape_of(static_cast<Marker>(i)));
    const int px = static_cast<int>(std::ceil(2.0f * extent * scale));
    g_rects[static_cast<size_t>(i)] = {atlas->AddCustomRectRegular(px, px), scale};
  }
}

void paint_marker_sprites() {
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;
  atlas->GetTexDataAsRGBA32(&pixels, &width, &height);
  if (!pixels) return;
  for (int i = 0; i < kMarkerCount; ++i) {
    const SpriteRect& r = g_rects[static_cast<size_t>(i)];
    const ImFontAtlasCustomRect* rect = r.id >= 0 ? atlas->GetCustomRectByIndex(r.id) : nullptr;
    if (!rect || !rect->IsPacked()) continue;
    const Marker marker = static_cast<Marker>(i);
    const MarkerShape s = shape_of(marker);
    const ImVec4 oc = ImGui::ColorConvertU32ToFloat4(s.outline_color);
    for (int y = 0; y < rect->Height; ++y) {
      for (int x = 0; x < rect->Width; ++x) {
        // 4x4 samples of the texel, in logical units from the sprite's centre.
        float fill = 0.0f, outline = 0.0f;
        for (int sy = 0; sy < 4; ++sy) {
          for (int sx = 0; sx < 4; ++sx) {
            const ImVec2 p((static_cast<float>(x) + (static_cast<float>(sx) + 0.5f) / 4.0f - 0.5f * static_cast<float>(rect->Width)) / r.scale,
                           (static_cast<float>(y) + (static_cast<float>(sy) + 0.5f) / 4.0f - 0.5f * static_cast<float>(rect->Height)) / r.scale);
            const float d = edge_distance(s, p);
            if (d <= -0.5f * s.outline) fill += 1.0f;
            else if (d <= 0.5f * s.outline) outline += 1.0f;
          }
        }
        fill /= 16.0f;
        outline /= 16.0f;
        const float a = fill + outline;
        unsigned char* t = pixels + (static_cast<size_t>(rect->Y + y) * static_cast<size_t>(width) + static_cast<size_t>(rect->X + x)) * 4;
        // Colour: white where filled (the vertex colour shows), the outline colour on the edge.
        const float k = a > 0.0f ? outline / a : 0.0f;
        t[0] = static_cast<unsigned char>(std::lround(255.0f * (1.0f + k * (oc.x - 1.0f))));
        t[1] = static_cast<unsigned char>(std::lround(255.0f * (1.0f + k * (oc.y - 1.0f))));
        t[2] = static_cast<unsigned char>(std::lround(255.0f * (1.0f + k * (oc.z - 1.0f))));
        t[3] = static_cast<unsigned char>(std::lround(255.0f * std::clamp(a, 0.0f, 1.0f)));
      }
    }
  }
}

bool marker_rect(Marker marker, int& x, int& y, int& width, int& height) {
  const SpriteRect& r = g_rects[static_cast<size_t>(marker)];
  const ImFontAtlasCustomRect* rect = r.id >= 0 ? ImGui::GetIO().Fonts->GetCustomRectByIndex(r.id) : nullptr;
  if (!rect || !rect->IsPacked()) return false;
  x = rect->X;
  y = rect->Y;
  width = rect->Width;
  height = rect->Height;
  return true;
}

void draw_marker(ImDrawList* dl, Marker marker, ImVec2 centre, ImU32 color) {
  const SpriteRect& r = g_rects[static_cast<size_t>(marker)];
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  const ImFontAtlasCustomRect* rect = r.id >= 0 ? atlas->GetCustomRectByIndex(r.id) : nullptr;
  if (!rect || !rect->IsPacked()) return;
  ImVec2 uv0, uv1;
  atlas->CalcCustomRectUV(rect, &uv0, &uv1);
  // The sprite's pixel size in logical units (it was rounded up to whole pixels).
  const ImVec2 half(0.5f * static_cast<float>(rect->Width) / r.scale, 0.5f * static_cast<float>(rect->Height) / r.scale);
  dl->PrimReserve(6, 4);
  dl->PrimRectUV(ImVec2(centre.x - half.x, centre.y - half.y), ImVec2(centre.x + half.x, centre.y + half.y), uv0, uv1, color);
}

}  // namespace meihua::ui

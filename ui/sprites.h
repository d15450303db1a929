// meihua editor: marker sprites baked into ImGui's font atlas. A key diamond or a curve
// dot drawn with ImGui's shapes is 10-22 small anti-aliased triangles; on lavapipe small
// triangles cost far more than their pixels, and a thousand keys were a third of the UI's
// GPU time. Baked into the atlas (anti-aliased, outline included) each marker is one
// textured quad: 2 triangles, the same look.
//
// Use: after adding the fonts and before the atlas is built, add_marker_sprites(scale);
// after it is built (ImFontAtlas::GetTexDataAsRGBA32), paint_marker_sprites(); then the
// backend uploads the atlas as usual. draw_marker() adds the quad to a draw list whose
// current texture is the font atlas (the default in every ImGui window).
#pragma once

#include <imgui.h>

namespace meihua::ui {

enum class Marker {
  diamond,           // timeline key: the fill is the vertex colour, a dark outline
  diamond_selected,  // a selected key: white fill (vertex colour white), orange outline, 1 px larger
  dot,               // curve-editor key: a disc in the vertex colour
  dot_selected,      // a selected curve key: a larger disc
};
constexpr int kMarkerCount = 4;

// Half sizes in logical units (the shape, without its outline or margin).
constexpr float kDiamondHalf = 5.5f;
constexpr float kDotRadius = 4.0f;

// Registers one custom rectangle per marker in the current context's font atlas, sized for
// a UI drawn `scale` times larger than logical units (the atlas holds pixels).
void add_marker_sprites(float scale);

// Rasterises the markers (4x4 samples a texel) into the atlas's RGBA32 pixels. The atlas
// must be built with the rectangles add_marker_sprites registered.
void paint_marker_sprites();

// One marker centred at `centre` (logical units), tinted by `color` (ImGui packing).
void draw_marker(ImDrawList* dl, Marker marker, ImVec2 centre, ImU32 color);

// Where the marker's sprite lies in the atlas (pixels), for tests; false before
// add_marker_sprites or when the atlas has not packed it.
bool marker_rect(Marker marker, int& x, int& y, int& width, int& height);

}  // namespace meihua::ui

#include "ui/export_menu.h"

#include "core/choreography/routine_check.h"
#include "export/export_bvh.h"
#include "export/export_gltf.h"

#include <cstdio>
#include <filesystem>

namespace meihua::ui {

std::string export_path(const EditorModel& m, ExportKind kind) {
  const char* ext = kind == ExportKind::gltf ? ".glb" : ".bvh";
  if (m.path.empty()) return std::string("demo") + ext;
  return std::filesystem::path(m.path).replace_extension(ext).string();
}

bool export_document(EditorModel& m, ExportKind kind) {
  const std::string path = export_path(m, kind);
  const std::vector<PerformanceError> jumps = check_routine_jumps(m.doc, m.path.empty() ? "demo" : m.path);
  if (!jumps.empty()) {
    m.status = "not exported: " + jumps.front().to_string();
    return false;
  }
  std::optional<Error> err;
  char done[160] = "";
  if (kind == ExportKind::gltf) {
    GltfExportOptions o;
    o.bake.fps = m.doc.fps;
    GltfExportReport r;
    err = export_gltf(m.doc, path, o, &r);
    std::snprintf(done, sizeof done, "exported %s (%zu bytes, largest error %.3f mm)", path.c_str(), r.bytes,
                  r.bake.max_error * 1e3);
  } else {
    BvhExportOptions o;
    o.fps = m.doc.fps;
    BvhExportReport r;
    err = export_bvh(m.doc, path, o, &r);
    std::snprintf(done, sizeof done, "exported %s (%d frames, largest error %.3f mm)", path.c_str(), r.frames, r.max_error * 1e3);
  }
  m.status = err ? "export failed: " + err->message : std::string(done);
  return !err;
}

}  // namespace meihua::ui

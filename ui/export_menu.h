// The editor's File > Export: the document as glTF 2.0 or BVH through the export library
// (src/export), the same files `meihua export` writes with its default options.
#pragma once

#include "ui/editor_model.h"

#include <string>
#include <string_view>

namespace meihua::ui {

enum class ExportKind { gltf, bvh };

// Where File > Export writes: next to the document's file with its extension replaced
// (`perf.json` -> `perf.glb`), or `demo.glb` / `demo.bvh` in the working folder for the demo.
std::string export_path(const EditorModel& m, ExportKind kind);

// Exports the document (refused, like `meihua export`, when a routine jump cannot be made)
// and puts what was written, or what went wrong, in m.status. True when written.
bool export_document(EditorModel& m, ExportKind kind);

}  // namespace meihua::ui

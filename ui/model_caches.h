// meihua editor: what the commands derive from the document and keep between calls, held
// by the EditorModel (ui/editor_model.h): not part of the document, not undone, not copied
// with the model.
#pragma once

#include "core/choreography/routine_edits.h"
#include "ui/editor_model.h"
#include "ui/rhythm.h"

#include <cstdint>
#include <vector>

namespace meihua::ui {

// The generation of the document as the last routine or stage command left it (each
// command knows it already), so the next command does not generate the whole routine
// again to learn it: keyed by the model, its epoch and the history revision.
struct GenerationCache {
  const EditorModel* model = nullptr;
  uint64_t epoch = 0, revision = 0;
  size_t prefix = 0;  // items that generate
  GeneratedRoutine g;
  bool valid = false;
};

// What each routine item's exaggeration came to (item_rhythm), for the document state the
// keys name.
struct ItemRhythmCache {
  const EditorModel* model = nullptr;
  uint64_t epoch = ~uint64_t{0}, revision = 0;
  size_t size = 0;
  std::vector<ItemRhythm> items;
};

struct ModelCaches {
  GenerationCache generation;
  ItemRhythmCache item_rhythm;
};

}  // namespace meihua::ui

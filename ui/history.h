// meihua editor: the undo history of one document (no ImGui).
//
// Every edit of a Performance goes through History::perform: it names the parts of the
// document the edit may change, copies them before and after the edit runs, and so can
// put either state back. Undo walks back to the document as loaded; redo walks forward
// again until a new edit cuts the redo branch off.
//
// Continuous gestures (dragging keys or handles) call perform once a frame with the same
// non-zero `merge` id: the calls fold into one entry that keeps the state from before the
// first call, so one undo reverts the whole drag.
#pragma once

#include "core/performance.h"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meihua::ui {

// Which parts of a Performance an edit may change (a bit mask).
using PartMask = uint32_t;
constexpr PartMask track_part(TrackId id) { return PartMask{1} << static_cast<unsigned>(id); }
constexpr PartMask kAllTracks = (PartMask{1} << kTrackCount) - 1;
constexpr PartMask kJumpsPart = PartMask{1} << kTrackCount;        // timeline.jumps
constexpr PartMask kRoutinePart = PartMask{1} << (kTrackCount + 1); // routine + start poles/yaw
constexpr PartMask kSettingsPart = PartMask{1} << (kTrackCount + 2); // name, fps, g, poles, tempo, audio, exaggeration
constexpr PartMask kWholeDocument = kAllTracks | kJumpsPart | kRoutinePart | kSettingsPart;

// A copy of some parts of a document.
struct DocumentParts {
  PartMask parts = 0;
  std::array<std::vector<Key>, kTrackCount> tracks;  // those in `parts`
  std::vector<JumpSpan> jumps;
  std::vector<RoutineItem> routine;
  int start_left_pole = -1, start_right_pole = -1;
  float start_yaw = 0.0f;
  std::vector<KeyEdit> edits;  // with the routine
  std::string name;
  double fps = 30.0, g = 9.81;
  std::vector<Pole> poles;
  std::optional<TempoMap> tempo;  // with the settings
  std::string audio;
  float exaggerate = 1.0f;  // the whole routine's, with the settings
};
// Copies `parts` of `doc`; restore() writes them back (other parts are left alone).
DocumentParts capture(const Performance& doc, PartMask parts);
void restore(Performance& doc, const DocumentParts& copy);

class History {
 public:
  // An edit changes `doc` and returns true, or leaves it exactly as it was and returns
  // false (refused or nothing to do): then nothing is recorded.
  using Edit = std::function<bool(Performance& doc)>;

  // Runs `edit`, recording `parts` (a superset of what it changes) under `label`.
  // merge != 0: folds into the previous entry when that has the same merge id and
  // nothing was undone or ended in between. Returns what `edit` returned.
  bool perform(Performance& doc, std::string_view label, PartMask parts, const Edit& edit, uint64_t merge = 0);
  // The next perform starts a new entry even with the same merge id.
  void end_merge() { merge_open_ = false; }

  bool can_undo() const { return position_ > 0; }
  bool can_redo() const { return position_ < entries_.size(); }
  // Label of the entry undo / redo would apply ("" when none).
  std::string_view undo_label() const;
  std::string_view redo_label() const;
  bool undo(Performance& doc);
  bool redo(Performance& doc);

  // Identifies the document's current state: equal revisions mean equal documents
  // (0 = as loaded). A merged drag step gets a fresh revision.
  uint64_t revision() const { return position_ == 0 ? 0 : entries_[position_ - 1].revision; }
  size_t size() const { return entries_.size(); }
  size_t position() const { return position_; }  // entries applied
  // Forget everything (after loading another document).
  void clear();

 private:
  struct Entry {
    std::string label;
    uint64_t merge = 0;
    uint64_t revision = 0;
    DocumentParts before, after;
  };
  std::vector<Entry> entries_;
  size_t position_ = 0;
  uint64_t next_revision_ = 1;
  bool merge_open_ = false;
};

}  // namespace meihua::ui

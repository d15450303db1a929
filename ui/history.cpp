#include "ui/history.h"

#include <tuple>

namespace meihua::ui {

namespace {

// What the routine and settings parts hold, as tuples of references: DocumentParts names
// its copies as Performance names the fields, so one list serves both directions.
constexpr auto routine_fields = [](auto& x) {
  return std::tie(x.routine, x.start_left_pole, x.start_right_pole, x.start_yaw, x.edits);
};
constexpr auto settings_fields = [](auto& x) { return std::tie(x.name, x.fps, x.g, x.poles, x.tempo, x.audio, x.exaggerate); };

// Track i's keys, the jump spans: in a Performance they sit in its timeline.
std::vector<Key>& keys_of(Performance& doc, size_t i) { return doc.timeline.tracks[i].keys; }
const std::vector<Key>& keys_of(const Performance& doc, size_t i) { return doc.timeline.tracks[i].keys; }
std::vector<Key>& keys_of(DocumentParts& copy, size_t i) { return copy.tracks[i]; }
const std::vector<Key>& keys_of(const DocumentParts& copy, size_t i) { return copy.tracks[i]; }
auto& jumps_of(auto& x) {
  if constexpr (requires { x.timeline; }) {
    return x.timeline.jumps;
  } else {
    return x.jumps;
  }
}

// Copies `parts` from a document to a copy (capture) or back (restore).
template <class From, class To>
void copy_parts(const From& from, To& to, PartMask parts) {
  for (size_t i = 0; i < static_cast<size_t>(kTrackCount); ++i) {
    if (parts & track_part(static_cast<TrackId>(i))) keys_of(to, i) = keys_of(from, i);
  }
  if (parts & kJumpsPart) jumps_of(to) = jumps_of(from);
  if (parts & kRoutinePart) routine_fields(to) = routine_fields(from);
  if (parts & kSettingsPart) settings_fields(to) = settings_fields(from);
}

}  // namespace

DocumentParts capture(const Performance& doc, PartMask parts) {
  DocumentParts out;
  out.parts = parts;
  copy_parts(doc, out, parts);
  return out;
}

void restore(Performance& doc, const DocumentParts& copy) {
  copy_parts(copy, doc, copy.parts);
}

namespace {

// Adds to `into` the parts of `from` it does not hold yet.
void add_parts(DocumentParts& into, const DocumentParts& from) {
  const PartMask extra = from.parts & ~into.parts;
  if (!extra) return;
  DocumentParts merged = from;
  merged.parts = extra;
  Performance scratch;
  restore(scratch, into);
  restore(scratch, merged);
  into = capture(scratch, into.parts | extra);
}

}  // namespace

bool History::perform(Performance& doc, std::string_view label, PartMask parts, const Edit& edit, uint64_t merge) {
  DocumentParts before = capture(doc, parts);
  if (!edit(doc)) {
    restore(doc, before);  // an edit that refuses must not leave half a change behind
    return false;
  }
  DocumentParts after = capture(doc, parts);
  const bool merging = merge != 0 && merge_open_ && position_ == entries_.size() && position_ > 0 &&
                       entries_.back().merge == merge;
  if (merging) {
    Entry& last = entries_.back();
    add_parts(last.before, before);  // parts this step touches for the first time
    add_parts(after, last.after);    // keep parts earlier steps changed
    last.after = std::move(after);
    last.revision = next_revision_++;
    return true;
  }
  entries_.resize(position_);  // a new edit cuts off the redo branch
  entries_.push_back({std::string(label), merge, next_revision_++, std::move(before), std::move(after)});
  position_ = entries_.size();
  merge_open_ = merge != 0;
  return true;
}

std::string_view History::undo_label() const { return can_undo() ? std::string_view(entries_[position_ - 1].label) : ""; }
std::string_view History::redo_label() const { return can_redo() ? std::string_view(entries_[position_].label) : ""; }

bool History::undo(Performance& doc) {
  if (!can_undo()) return false;
  --position_;
  restore(doc, entries_[position_].before);
  merge_open_ = false;
  return true;
}

bool History::redo(Performance& doc) {
  if (!can_redo()) return false;
  restore(doc, entries_[position_].after);
  ++position_;
  merge_open_ = false;
  return true;
}

void History::clear() {
  entries_.clear();
  position_ = 0;
  merge_open_ = false;
}

}  // namespace meihua::ui

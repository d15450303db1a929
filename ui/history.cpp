#include "ui/history.h"

namespace meihua::ui {

DocumentParts capture(const Performance& doc, PartMask parts) {
  DocumentParts out;
  out.parts = parts;
  for (int i = 0; i < kTrackCount; ++i) {
    if (parts & track_part(static_cast<TrackId>(i))) out.tracks[static_cast<size_t>(i)] = doc.timeline.tracks[static_cast<size_t>(i)].keys;
  }
  if (parts & kJumpsPart) out.jumps = doc.timeline.jumps;
  if (parts & kRoutinePart) {
    out.routine = doc.routine;
    out.start_left_pole = doc.start_left_pole;
    out.start_right_pole = doc.start_right_pole;
    out.start_yaw = doc.start_yaw;
    out.edits = doc.edits;
  }
  if (parts & kSettingsPart) {
    out.name = doc.name;
    out.fps = doc.fps;
    out.g = doc.g;
    out.poles = doc.poles;
    out.tempo = doc.tempo;
    out.audio = doc.audio;
    out.exaggerate = doc.exaggerate;
  }
  return out;
}

void restore(Performance& doc, const DocumentParts& copy) {
  for (int i = 0; i < kTrackCount; ++i) {
    if (copy.parts & track_part(static_cast<TrackId>(i))) doc.timeline.tracks[static_cast<size_t>(i)].keys = copy.tracks[static_cast<size_t>(i)];
  }
  if (copy.parts & kJumpsPart) doc.timeline.jumps = copy.jumps;
  if (copy.parts & kRoutinePart) {
    doc.routine = copy.routine;
    doc.start_left_pole = copy.start_left_pole;
    doc.start_right_pole = copy.start_right_pole;
    doc.start_yaw = copy.start_yaw;
    doc.edits = copy.edits;
  }
  if (copy.parts & kSettingsPart) {
    doc.name = copy.name;
    doc.fps = copy.fps;
    doc.g = copy.g;
    doc.poles = copy.poles;
    doc.tempo = copy.tempo;
    doc.audio = copy.audio;
    doc.exaggerate = copy.exaggerate;
  }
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

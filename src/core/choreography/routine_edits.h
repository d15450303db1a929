// meihua core: routine changes that keep the user's key edits.
//
// Every key the choreographer generates belongs to one routine item (or to the start):
// the keys a track gains while the item is generated (ChoreographyState::keys counts
// them). A hand edit of a generated key is its difference from that key (KeyEdit: time,
// position and yaw offsets, a replaced ease or interpolation). Changing the routine
// regenerates from the first changed item on: the keys before it stay exactly as they
// are (byte for byte in the saved file); the items after the changed ones are generated
// anew and their edits re-applied relative to the new keys; the edits of the changed
// items themselves are dropped, and plan_routine_change() says which beforehand.
// Tracks whose key count no longer matches the generated one (keys inserted or deleted
// by hand) cannot be mapped: their edits after the change are dropped (and listed).
#pragma once

#include "core/choreography/choreography.h"
#include "core/performance.h"

#include "core/io/json_document.h"

#include <functional>
#include <string>
#include <vector>

namespace meihua {

// The unedited keys the routine generates and the generator's state before each item.
struct GeneratedRoutine {
  Timeline keys;
  std::vector<ChoreographyState> states;  // routine.size() + 1 entries
};
// Generates doc's routine without touching doc. Error as generate_timeline.
std::optional<Error> generate_routine(const Performance& doc, GeneratedRoutine* out);

// A generated key with a hand edit applied: its time moved by e.dt * time_scale (the
// scale of its item's length, when the rhythm changed it), its position, yaw, ease and
// interpolation as edited.
Key apply_key_edit(const Key& generated, const KeyEdit& e, double time_scale = 1.0);

// The hand edits of `doc.timeline` against `generated`: for each track whose key count
// matches, each key that differs from its generated key. Tracks that do not match are
// named in *unmapped (optional).
std::vector<KeyEdit> diff_key_edits(const Performance& doc, const GeneratedRoutine& generated,
                                    std::vector<std::string>* unmapped = nullptr);

// "left_foot key 2 of routine[3] (action AS2)", "pelvis key 0 of the start".
std::string describe_key_edit(const Performance& doc, const KeyEdit& edit);

// What changing the routine to `routine` does: items [first, old_end) of the current
// routine are replaced by [first, new_end) of the new one; the rest is kept (shifted).
struct RoutineChange {
  size_t first = 0, old_end = 0, new_end = 0;
  std::vector<KeyEdit> kept;       // edits of items after the change (re-applied, new item indices)
  std::vector<KeyEdit> dropped;    // edits of changed items, or on unmapped tracks
  std::vector<std::string> dropped_text;  // describe_key_edit of each dropped edit
};
RoutineChange plan_routine_change(const Performance& doc, const GeneratedRoutine& generated,
                                  const std::vector<RoutineItem>& routine);

// Changes doc's routine to `routine`: keeps the keys before the first changed item,
// generates the rest from there and re-applies the kept edits; `generated` (doc's
// current generation, e.g. from generate_routine) is replaced by the new one. doc.edits
// becomes every edit the new timeline carries. On error nothing changes.
std::optional<Error> change_routine(Performance& doc, GeneratedRoutine& generated,
                                                std::vector<RoutineItem> routine, RoutineChange* report = nullptr);

// Changes doc's poles (and start stance) to `stage`'s and regenerates the whole
// routine, re-applying every hand edit relative to its item's new keys (the edits that
// no longer fit are dropped and listed in *dropped). On error nothing changes.
std::optional<Error> change_stage(Performance& doc, GeneratedRoutine& generated, std::vector<Pole> poles,
                                              int start_left, int start_right,
                                              std::vector<std::string>* dropped = nullptr);

// ---- the file's "edits" field (docs/performance_format.md) ---------------------------
// Appends `,\n  "edits": [...]` to `out` when there are edits (nothing otherwise).
void append_key_edits_json(std::string& out, const std::vector<KeyEdit>& edits);
// Reads the "edits" array `v` at JSON pointer `pointer`; every problem goes to `error`
// (pointer, message). Item and key indices are checked against perf.routine.
void read_key_edits(const JsonValue& v, const std::string& pointer, Performance& perf,
                    const std::function<void(const std::string&, std::string)>& error);

}  // namespace meihua

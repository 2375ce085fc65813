// Which frames of a motion a run renders, as a command line writes them: comma-separated
// pieces, each one frame "50", an inclusive range "100-200", or a stepped range
// "A:B[:STEP]" whose ends may be left out ("A:" to the last frame, ":B" from the first).
// "1,50,100-200" and "1:100:10,500" are lists; an empty text is every frame.
//
// A list is resolved against the motion into frame numbers in the order written. A frame
// may appear once: a run writes one file per frame, and a repeat would write one file
// twice (and, numbered by position, name one picture by two numbers). Shards split the
// resolved list (shard.h), so its length, not the motion's, is what they divide.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace kinema {

struct FramePiece {
  std::optional<long long> first, last;  // frame numbers, inclusive; nullopt: the motion's end
  long long step = 1;                    // at least 1
  std::string text;                      // as written, for messages
  bool operator==(const FramePiece&) const = default;
};

struct FrameList {
  std::vector<FramePiece> pieces;  // none: every frame
  bool every_frame() const { return pieces.empty(); }
};

// Parses the text above. InputError saying what is wrong, in the list's own words (no
// option name: the command line adds it), for a piece that is not one of the forms, a step
// below 1, or a range that runs backwards.
FrameList parse_frame_list(std::string_view text);

// The frame numbers `list` names of a motion with frames `first_frame` to `last_frame`, in
// the list's order. InputError when a piece reaches outside the motion or a frame is named
// twice. The result has at most last_frame - first_frame + 1 entries, whatever the text.
std::vector<int> resolve_frame_list(const FrameList& list, int first_frame, int last_frame);

// Whether `frames` are consecutive and increasing (what a video, which has no gaps, needs).
bool is_contiguous(const std::vector<int>& frames);

}  // namespace kinema

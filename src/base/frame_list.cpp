#include "kinema/base/frame_list.h"

#include <string>

#include "kinema/base/error.h"
#include "kinema/base/text.h"

namespace kinema {
namespace {

const char* const forms = "expected a frame N, a range A-B or A:B[:STEP], comma-separated";

// A frame number, or nullopt for an end left out. Wider than the frame numbers, so that a
// number beyond them is outside the motion rather than a parse error.
std::optional<long long> end_number(std::string_view piece, std::string_view part,
                                    bool may_be_empty) {
  if (part.empty() && may_be_empty) return std::nullopt;
  long long value = 0;
  if (!parse_number(part, value)) throw InputError(quote(piece) + ": " + forms);
  return value;
}

FramePiece parse_piece(std::string_view piece) {
  FramePiece result;
  result.text = piece;
  if (piece.empty()) throw InputError(std::string("an empty piece: ") + forms);
  const std::size_t colon = piece.find(':');
  // "A-B": a dash after the first character (a leading one is a minus sign).
  const std::size_t dash = piece.find('-', 1);
  if (colon != std::string_view::npos) {
    const std::size_t second = piece.find(':', colon + 1);
    result.first = end_number(piece, piece.substr(0, colon), true);
    result.last =
        end_number(piece,
                   piece.substr(colon + 1, second == std::string_view::npos ? std::string_view::npos
                                                                            : second - colon - 1),
                   true);
    if (second != std::string_view::npos)
      result.step = end_number(piece, piece.substr(second + 1), true).value_or(1);
  } else if (dash != std::string_view::npos) {
    result.first = end_number(piece, piece.substr(0, dash), false);
    result.last = end_number(piece, piece.substr(dash + 1), false);
  } else {
    result.first = result.last = end_number(piece, piece, false);
  }
  if (result.step < 1) throw InputError(quote(piece) + ": the step must be at least 1");
  if (result.first && result.last && *result.first > *result.last)
    throw InputError(quote(piece) + ": the first frame is after the last");
  return result;
}

}  // namespace

FrameList parse_frame_list(std::string_view text) {
  FrameList list;
  if (text.empty()) return list;
  for (std::size_t begin = 0;;) {
    const std::size_t comma = text.find(',', begin);
    list.pieces.push_back(parse_piece(text.substr(
        begin, comma == std::string_view::npos ? std::string_view::npos : comma - begin)));
    if (comma == std::string_view::npos) break;
    begin = comma + 1;
  }
  return list;
}

std::vector<int> resolve_frame_list(const FrameList& list, int first_frame, int last_frame) {
  std::vector<int> frames;
  if (last_frame < first_frame) return frames;
  const long long count = (long long)last_frame - first_frame + 1;
  if (list.every_frame()) {
    frames.reserve(std::size_t(count));
    for (long long f = first_frame; f <= last_frame; ++f) frames.push_back(int(f));
    return frames;
  }
  // Each frame once: with this, the list can never hold more frames than the motion, so
  // "1:1000000,1:1000000" costs no more than one pass over the motion.
  std::vector<bool> listed(std::size_t(count), false);
  for (const FramePiece& piece : list.pieces) {
    const long long first = piece.first.value_or(first_frame);
    const long long last = piece.last.value_or(last_frame);
    // Backwards pieces were refused when parsed: first > last here is "A:" or ":B" past the
    // motion's far end.
    if (first > last || first < first_frame || last > last_frame) {
      throw InputError((first == last ? "frame " + piece.text : quote(piece.text)) +
                       " is outside the motion, which has frames " + std::to_string(first_frame) +
                       " to " + std::to_string(last_frame));
    }
    // Counted, so that a step beyond the motion cannot overflow.
    for (long long k = 0; k <= (last - first) / piece.step; ++k) {
      const long long frame = first + k * piece.step;
      if (listed[std::size_t(frame - first_frame)])
        throw InputError("frame " + std::to_string(frame) + " is listed twice");
      listed[std::size_t(frame - first_frame)] = true;
      frames.push_back(int(frame));
    }
  }
  return frames;
}

bool is_contiguous(const std::vector<int>& frames) {
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (frames[i] != frames[i - 1] + 1) return false;
  return true;
}

}  // namespace kinema

// Before/after comparison strips: what a time warp did, in one picture.
//
// Rows mode: the top row is the original motion, the bottom row the warped one, both
// sampled at the same N instants (columns) and seen by the same fixed camera, so that the
// motion reads left to right and a column compares the two at one moment. Overlay mode:
// one row, the warped figure drawn over a translucent ghost of the original. Under the
// rows, when a warp curve is given, a plot of it: new frame against old frame, the pins
// marked, the identity dashed.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <string>

#include "kinema/motion.h"
#include "kinema/render/clip.h"
#include "kinema/render/renderer.h"
#include "kinema/skeleton.h"
#include "kinema/timewarp.h"

namespace kinema::render {

struct StripOptions {
  int columns = 6;
  int cell_width = 320;
  int cell_height = 240;
  bool overlay = false;
  std::string before_name = "original";  // row labels in the left margin
  std::string after_name = "warped";
  std::string title;  // a line over the rows; empty for none
  // Style, background, camera angles. The camera mode is always fixed; with no azimuth
  // given the camera looks at the side of the original's travel, so it runs left to right.
  ClipOptions clip;
  float ghost_opacity = 0.3f;
};

// The instants (seconds from each motion's start) the columns show: evenly spaced from 0
// to the end of the longer of the two motions.
std::vector<double> strip_instants(const Motion& before, const Motion& after, int columns);

// The frame index of `motion` shown at `seconds` (nearest frame, clamped to the motion).
int frame_index_at(const Motion& motion, double seconds);

// Renders the strip as one 8-bit RGB image. `curve` may be null (e.g. comparing with
// another recorded motion): then there is no plot.
OIIO::ImageBuf render_strip(render::Renderer& renderer, const Skeleton& skeleton,
                            const Motion& before, const Motion& after, const WarpCurve* curve,
                            const StripOptions& options);

}  // namespace kinema::render

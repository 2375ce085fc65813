// Reports of a directory comparison (compare.h): JUnit XML for CI systems, and a static
// HTML page for the people who look at what changed.
#pragma once

#include <OpenImageIO/imagebuf.h>

#include <memory>
#include <string>

#include "kinema/oiio/compare.h"

namespace kinema {

// The comparison as JUnit XML in the dialect of Ant's XMLJUnitResultFormatter, which
// Jenkins, GitLab (artifacts:reports:junit) and GitHub's test-report actions read: one
// <testsuites> holding one <testsuite>, one <testcase> per pair named by its relative path,
// a <failure> with the error figures in its message for each failed or missing pair and
// each new file (unless `allow_new`: then <skipped>), and the thresholds as <properties>.
std::string junit_report(const DirectoryComparison& comparison, bool allow_new);

// A self-contained HTML report in a directory: index.html and the images beside it in
// images/, no script or style from the network. Failing pairs come first, each with the
// expected image, the actual one, the difference (highlighted_difference_image: a change of
// one level shows) and a slider and flip between expected and actual; then missing and new
// files; the passing pairs collapsed below as thumbnails, loaded lazily, so that a report of
// thousands of frames opens at once.
//
// Use: construct (creates the directory), pass add_pair as the comparison's on_pair (it
// writes each pair's images, from any thread), then write_index with the result.
class HtmlReport {
 public:
  // Throws InputError when `directory` cannot be created or written. `thresholds` are the
  // comparison's: the difference images mark in magenta what is over thresholds.fail.
  HtmlReport(std::string directory, const CompareThresholds& thresholds);
  ~HtmlReport();
  HtmlReport(const HtmlReport&) = delete;
  HtmlReport& operator=(const HtmlReport&) = delete;

  // Writes the images for pair `index`. Safe to call from several threads at once. An
  // image it cannot write is noted on the page rather than thrown.
  void add_pair(std::size_t index, const PairResult& pair, const std::string& expected_dir,
                const std::string& actual_dir, const OIIO::ImageBuf* expected,
                const OIIO::ImageBuf* actual);

  // Writes index.html (atomically). Returns its path.
  std::string write_index(const DirectoryComparison& comparison, bool allow_new);

  // Thumbnails of passing pairs are at most this wide and high, keeping the aspect.
  static constexpr int thumbnail_side_px = 160;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// `text` safe in XML and HTML, text or attribute: each line through escape_for_terminal
// (text.h: control characters, which XML 1.0 does not allow, and bytes that are not UTF-8
// become \xNN), and U+FFFE and U+FFFF (valid UTF-8 but not XML characters) the same way,
// then &, <, >, " and ' as character references. Line ends stay.
std::string escape_xml(std::string_view text);

}  // namespace kinema

#include "kinema/oiio/compare_report.h"

#include <OpenImageIO/imagebufalgo.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <optional>
#include <vector>

#include "kinema/base/error.h"
#include "kinema/base/file.h"
#include "kinema/base/text.h"
#include "report_files.h"

namespace kinema {
namespace fs = std::filesystem;
namespace {

std::string number(double value, const char* format = "%.6g") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// What a failing, missing or new pair says in a report, after its verdict.
std::string pair_message(const PairResult& pair, const CompareThresholds& thresholds,
                         const DirectoryComparison& c) {
  switch (pair.status) {
    case PairStatus::missing:
      return "missing: in " + c.expected_dir + " but not in " + c.actual_dir;
    case PairStatus::added:
      return "new: in " + c.actual_dir + " but not in " + c.expected_dir;
    default:
      break;
  }
  // format_pair's line without its verdict and path.
  const std::string line = format_pair(pair, thresholds);
  const std::size_t colon = line.find(": ", line.find(' ') + 1 + pair.relative_path.size());
  return colon == std::string::npos ? std::string() : line.substr(colon + 2);
}

std::string thresholds_text(const CompareThresholds& t) {
  return "fail " + number(t.fail) + ", failpercent " + number(t.fail_percent) + ", hardfail " +
         number(t.hard_fail) + ", warn " + number(t.warn) + ", warnpercent " +
         number(t.warn_percent) + ", hardwarn " + number(t.hard_warn);
}

}  // namespace

namespace {

// `line` (through escape_for_terminal: control bytes and bytes that are not UTF-8 already
// escaped, so no C0 control and no surrogate is left) with the two code points XML 1.0
// also forbids, U+FFFE and U+FFFF (UTF-8 EF BF BE, EF BF BF), escaped the same way.
std::string without_xml_nonchars(std::string line) {
  for (std::size_t i = line.find("\xEF\xBF"); i != std::string::npos && i + 2 < line.size();
       i = line.find("\xEF\xBF", i + 1)) {
    if (line[i + 2] == '\xBE' || line[i + 2] == '\xBF')
      line.replace(i, 3, line[i + 2] == '\xBE' ? "\\xef\\xbf\\xbe" : "\\xef\\xbf\\xbf");
  }
  return line;
}

}  // namespace

std::string escape_xml(std::string_view text) {
  std::string out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    for (char c : without_xml_nonchars(escape_for_terminal(text.substr(start, end - start)))) {
      switch (c) {
        case '&':
          out += "&amp;";
          break;
        case '<':
          out += "&lt;";
          break;
        case '>':
          out += "&gt;";
          break;
        case '"':
          out += "&quot;";
          break;
        case '\'':
          out += "&#39;";
          break;
        default:
          out += c;
      }
    }
    if (end < text.size()) out += '\n';
    start = end + 1;
  }
  return out;
}

namespace {

// This machine's name and the time now in UTC (ISO 8601), for the test suite's attributes.
std::string host_name() {
  char host[256] = "localhost";
  if (::gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "localhost");
  host[sizeof host - 1] = '\0';
  return host;
}

std::string utc_timestamp() {
  char timestamp[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  std::strftime(timestamp, sizeof timestamp, "%Y-%m-%dT%H:%M:%S", &utc);
  return timestamp;
}

// The opening of the report: <testsuites>, <testsuite> with its counts and properties.
std::string junit_opening(const DirectoryComparison& c, bool allow_new) {
  int failures = 0, skipped = 0;
  for (const PairResult& pair : c.pairs) {
    if (pair.status == PairStatus::failed || pair.status == PairStatus::missing) ++failures;
    if (pair.status == PairStatus::added) ++(allow_new ? skipped : failures);
  }
  const std::string suite = "kinema diff " + c.expected_dir + " " + c.actual_dir;
  const std::string counts = " tests=\"" + std::to_string(c.pairs.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"0\"";
  const std::string time = " time=\"" + number(c.seconds, "%.3f") + "\"";
  std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  xml += "<testsuites name=\"kinema diff\"" + counts + time + ">\n";
  xml += "  <testsuite name=\"" + escape_xml(suite) + "\"" + counts + " skipped=\"" +
         std::to_string(skipped) + "\"" + time + " timestamp=\"" + utc_timestamp() +
         "\" hostname=\"" + escape_xml(host_name()) + "\">\n";
  xml += "    <properties>\n";
  const auto property = [&](const std::string& name, const std::string& value) {
    xml += "      <property name=\"" + name + "\" value=\"" + escape_xml(value) + "\"/>\n";
  };
  property("expected", c.expected_dir);
  property("actual", c.actual_dir);
  property("thresholds", thresholds_text(c.thresholds));
  xml += "    </properties>\n";
  return xml;
}

// A pair that did not pass, inside its <testcase>: skipped (new, allowed) or a failure.
std::string junit_outcome(const PairResult& pair, const DirectoryComparison& c, bool allow_new,
                          const std::string& message) {
  if (pair.status == PairStatus::added && allow_new)
    return "      <skipped message=\"" + message + "\"/>\n";
  const char* type = pair.status == PairStatus::missing ? "MissingImage"
                     : pair.status == PairStatus::added ? "NewImage"
                     : pair.compared                    ? "ImageDiffers"
                                                        : "ImageUnreadableOrResized";
  std::string body = message + "\n";
  if (pair.status == PairStatus::failed) {
    body = escape_xml(c.expected_dir + "/" + pair.relative_path) + " against " +
           escape_xml(c.actual_dir + "/" + pair.relative_path) + "\n";
    body += pair.compared ? escape_xml(format_comparison(pair.comparison, c.thresholds))
                          : message + "\n";
  }
  return "      <failure type=\"" + std::string(type) + "\" message=\"" + message + "\">" + body +
         "</failure>\n";
}

// One pair's <testcase>, closed at once when it passed without a warning.
std::string junit_test_case(const PairResult& pair, const DirectoryComparison& c, bool allow_new) {
  // Jenkins groups test cases by class name: the pair's directory, dotted.
  std::string group = fs::path(pair.relative_path).parent_path().generic_string();
  std::replace(group.begin(), group.end(), '/', '.');
  std::string xml = "    <testcase name=\"" + escape_xml(pair.relative_path) + "\" classname=\"" +
                    escape_xml(group.empty() ? "images" : "images." + group) + "\" time=\"" +
                    number(pair.seconds, "%.3f") + "\"";
  const std::string message = escape_xml(pair_message(pair, c.thresholds, c));
  if (pair.status == PairStatus::passed && !(pair.compared && pair.comparison.warned))
    return xml + "/>\n";
  xml += ">\n";
  if (pair.status == PairStatus::passed)
    xml += "      <system-out>WARN " + message + "</system-out>\n";
  else
    xml += junit_outcome(pair, c, allow_new, message);
  return xml + "    </testcase>\n";
}

}  // namespace

std::string junit_report(const DirectoryComparison& c, bool allow_new) {
  std::string xml = junit_opening(c, allow_new);
  for (const PairResult& pair : c.pairs) xml += junit_test_case(pair, c, allow_new);
  xml += "  </testsuite>\n</testsuites>\n";
  return xml;
}

// ---------------------------------------------------------------------------------------
// The HTML report.

namespace {

// The images of one pair in the report.
struct PairImages {
  std::string expected, actual, difference, thumbnail;  // relative to the directory
  int width = 0, height = 0, thumbnail_width = 0, thumbnail_height = 0;
  std::string problem;  // an image that could not be written
};

}  // namespace

struct HtmlReport::State {
  std::string directory;
  CompareThresholds thresholds;
  std::mutex mutex;
  std::vector<std::pair<std::size_t, PairImages>> images;  // by pair index, in any order
};

HtmlReport::HtmlReport(std::string directory, const CompareThresholds& thresholds)
    : state_(std::make_unique<State>()) {
  state_->directory = std::move(directory);
  state_->thresholds = thresholds;
  ensure_writable_directory(state_->directory);
  ensure_writable_directory((fs::path(state_->directory) / "images").string());
}

HtmlReport::~HtmlReport() = default;

namespace {

// An 8-bit copy (kinema's PNG encoder's input) of an image of any type.
OIIO::ImageBuf as_uint8(const OIIO::ImageBuf& image) {
  if (image.spec().format == OIIO::TypeDesc::UINT8 && image.localpixels()) return image;
  OIIO::ImageBuf out;
  out.copy(image, OIIO::TypeDesc::UINT8);
  return out;
}

}  // namespace

void HtmlReport::add_pair(std::size_t index, const PairResult& pair,
                          const std::string& expected_dir, const std::string& actual_dir,
                          const OIIO::ImageBuf* expected, const OIIO::ImageBuf* actual) {
  PairImages images;
  char stem[32];
  std::snprintf(stem, sizeof stem, "images/%05zu-", index);
  const auto write = [&](const char* what, const OIIO::ImageBuf& image) {
    const std::string relative = std::string(stem) + what + ".png";
    write_image_atomic((fs::path(state_->directory) / relative).string(), as_uint8(image));
    return relative;
  };
  const auto load = [](const std::string& path) { return decode_image(path, read_file(path)); };
  try {
    std::optional<OIIO::ImageBuf> loaded_expected, loaded_actual;
    const std::string expected_path = (fs::path(expected_dir) / pair.relative_path).string();
    const std::string actual_path = (fs::path(actual_dir) / pair.relative_path).string();
    if (pair.status == PairStatus::passed) {
      // A thumbnail of what was made now; identical files were not decoded.
      if (!actual) actual = &loaded_actual.emplace(load(actual_path));
      const int w = actual->spec().width, h = actual->spec().height;
      const double scale = std::min(1.0, double(thumbnail_side_px) / std::max(w, h));
      images.thumbnail_width = std::max(1, int(w * scale + 0.5));
      images.thumbnail_height = std::max(1, int(h * scale + 0.5));
      // A box filter: each thumbnail pixel the average of the pixels it covers, so that
      // thin bones stay visible rather than falling between samples.
      OIIO::ImageBuf small = OIIO::ImageBufAlgo::resize(
          *actual, "box", 0.0f,
          OIIO::ROI(0, images.thumbnail_width, 0, images.thumbnail_height, 0, 1, 0,
                    actual->nchannels()),
          1);
      if (small.has_error()) throw InputError(actual_path + ": " + one_line(small.geterror()));
      images.thumbnail = write("thumbnail", small);
    } else {
      if (!expected && pair.status != PairStatus::added && fs::exists(expected_path))
        expected = &loaded_expected.emplace(load(expected_path));
      if (!actual && pair.status != PairStatus::missing && fs::exists(actual_path))
        actual = &loaded_actual.emplace(load(actual_path));
      if (expected) images.expected = write("expected", *expected);
      if (actual) images.actual = write("actual", *actual);
      const OIIO::ImageBuf* shown = actual ? actual : expected;
      if (shown) images.width = shown->spec().width, images.height = shown->spec().height;
      if (pair.compared) {
        images.difference = write("difference", highlighted_difference_image(
                                                    *expected, *actual, state_->thresholds.fail));
      }
    }
  } catch (const std::exception& e) {
    images.problem = e.what();
  }
  std::lock_guard lock(state_->mutex);
  state_->images.emplace_back(index, std::move(images));
}

namespace {

// The first failing pairs' images load at once, as the page opens (lazily loaded, they were
// still blank in a headless browser's screenshot); everything further down loads when
// scrolled to, so that a page of thousands of frames opens fast.
constexpr std::size_t eager_failures = 10;

std::string image_tag(const std::string& src, const std::string& alt, int width, int height,
                      bool lazy, const std::string& extra = "") {
  std::string tag = "<img src=\"" + escape_xml(src) + "\" alt=\"" + escape_xml(alt) + "\"";
  if (width > 0)
    tag += " width=\"" + std::to_string(width) + "\" height=\"" + std::to_string(height) + "\"";
  return tag + (lazy ? " loading=\"lazy\"" : "") + extra + ">";
}

std::string figure(const std::string& src, const std::string& caption, int width, int height,
                   bool lazy) {
  if (src.empty()) return "";
  return "<figure><a href=\"" + escape_xml(src) + "\">" +
         image_tag(src, caption, width, height, lazy) + "</a><figcaption>" + caption +
         "</figcaption></figure>";
}

// The page's head and its summary: the verdict, the directories, the thresholds.
std::string report_head(const DirectoryComparison& c, bool ok) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + std::string(ok ? "PASS" : "FAIL") + ": kinema diff " +
          escape_xml(c.expected_dir) + " " + escape_xml(c.actual_dir) + "</title>\n";
  html += "<style>" + std::string(report_file("report.css")) + "</style>\n</head>\n<body>\n";
  html += "<h1>kinema diff</h1>\n";
  html += "<p class=\"summary\"><span class=\"" + std::string(ok ? "" : "bad") + "\">" +
          escape_xml(format_summary(c)) + "</span>";
  if (c.warned) html += " <span class=\"warn\">(" + std::to_string(c.warned) + " warned)</span>";
  html += "</p>\n<p>expected: <code>" + escape_xml(c.expected_dir) + "</code>, actual: <code>" +
          escape_xml(c.actual_dir) +
          "</code>; thresholds: " + escape_xml(thresholds_text(c.thresholds)) +
          ". Difference images: differing pixels red to yellow (a change of one level in 255 "
          "shows), over <code>--fail</code> magenta.</p>\n";
  return html;
}

// A pair that failed, is missing or is new: its figures, its three images and the slider
// that compares expected and actual; `lazy` images load as they scroll into view.
std::string failure_article(const DirectoryComparison& c, std::size_t i, const PairImages& images,
                            bool lazy, bool allow_new) {
  const PairResult& pair = c.pairs[i];
  const char* verdict = pair.status == PairStatus::failed    ? "FAIL"
                        : pair.status == PairStatus::missing ? "MISSING"
                        : allow_new                          ? "NEW (allowed)"
                                                             : "NEW";
  const char* kind = pair.status == PairStatus::failed    ? "failed"
                     : pair.status == PairStatus::missing ? "missing"
                                                          : "added";
  std::string html = "<article class=\"pair " + std::string(kind) + "\" id=\"pair-" +
                     std::to_string(i) + "\">\n<h2><span class=\"verdict\">" + verdict +
                     "</span> " + escape_xml(pair.relative_path) + "</h2>\n";
  html += "<p class=\"figures\">" + escape_xml(pair_message(pair, c.thresholds, c)) + "</p>\n";
  if (!images.problem.empty())
    html += "<p class=\"problem\">" + escape_xml(images.problem) + "</p>\n";
  html += "<div class=\"images\">\n";
  html += figure(images.expected, "expected", images.width, images.height, lazy);
  html += figure(images.actual, "actual", images.width, images.height, lazy);
  html += figure(images.difference, "difference", images.width, images.height, lazy);
  if (!images.expected.empty() && !images.actual.empty() && pair.compared) {
    html +=
        "<figure class=\"compare\"><div class=\"stack\">" +
        image_tag(images.expected, "expected", images.width, images.height, lazy) +
        image_tag(images.actual, "actual", images.width, images.height, lazy, " class=\"over\"") +
        "<div class=\"line\"></div></div>"
        "<div class=\"controls\"><input type=\"range\" min=\"0\" max=\"100\" value=\"50\" "
        "aria-label=\"split between expected and actual\"><button "
        "type=\"button\">flip</button><span class=\"showing\">expected | "
        "actual</span></div><figcaption>expected left of the line, actual right; flip "
        "(or click the picture) to switch between them whole</figcaption></figure>\n";
  }
  return html + "</div>\n</article>\n";
}

// A passing pair's thumbnail, marked when it warned.
std::string passed_thumbnail(const PairResult& pair, const PairImages& images) {
  const bool warned = pair.compared && pair.comparison.warned;
  std::string html = "<figure" + std::string(warned ? " class=\"warn\"" : "") + ">";
  if (!images.thumbnail.empty()) {
    html += image_tag(images.thumbnail, pair.relative_path, images.thumbnail_width,
                      images.thumbnail_height, true);
  }
  return html + "<figcaption>" + std::string(warned ? "WARN " : "") +
         escape_xml(pair.relative_path) + "</figcaption></figure>\n";
}

}  // namespace

std::string HtmlReport::write_index(const DirectoryComparison& c, bool allow_new) {
  std::vector<const PairImages*> by_index(c.pairs.size(), nullptr);
  {
    std::lock_guard lock(state_->mutex);
    for (const auto& [index, images] : state_->images)
      if (index < by_index.size()) by_index[index] = &images;
  }
  const PairImages none;
  const auto images_of = [&](std::size_t i) -> const PairImages& {
    return by_index[i] ? *by_index[i] : none;
  };

  // Failing pairs first, then missing and new files, each in path order.
  std::vector<std::size_t> failing, passing;
  for (const PairStatus status : {PairStatus::failed, PairStatus::missing, PairStatus::added}) {
    for (std::size_t i = 0; i < c.pairs.size(); ++i)
      if (c.pairs[i].status == status) failing.push_back(i);
  }
  for (std::size_t i = 0; i < c.pairs.size(); ++i)
    if (c.pairs[i].status == PairStatus::passed) passing.push_back(i);

  std::string html = report_head(c, c.ok(allow_new));
  html += "<main id=\"failures\">\n";
  for (std::size_t k = 0; k < failing.size(); ++k)
    html += failure_article(c, failing[k], images_of(failing[k]), k >= eager_failures, allow_new);
  html += "</main>\n";
  html += "<details id=\"passed\"><summary>" + std::to_string(passing.size()) +
          " passed</summary>\n<div class=\"thumbs\">\n";
  for (const std::size_t i : passing) html += passed_thumbnail(c.pairs[i], images_of(i));
  html += "</div>\n</details>\n";
  html += "<script>" + std::string(report_file("report.js")) + "</script>\n</body>\n</html>\n";

  const std::string path = (fs::path(state_->directory) / "index.html").string();
  write_file_atomic(path, html);
  return path;
}

}  // namespace kinema

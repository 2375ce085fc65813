// The keyword arguments of kinema.Renderer, kinema.render, kinema.strip and kinema.still: one table
// per kind of option, each entry its name (`kinema render`'s flag without the dashes, or the
// library's field), its default as help() shows it (taken from the library's option
// structs, so that Python and the CLI cannot drift apart), its help, and how it sets the
// job. A keyword not given leaves the struct's default.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "binding.h"
#include "kinema/render/render_job.h"
#include "kinema/render/scene_job.h"
#include "kinema/render/still.h"
#include "kinema/render/strip_job.h"

namespace kinema::python {

template <class Target>
struct Keyword {
  const char* name;
  std::string default_text;
  std::string help;
  std::function<void(Target& target, py::handle value)> set;
};
template <class Target>
using Keywords = std::vector<Keyword<Target>>;

// What one picture looks like (RenderJob::clip): size, camera, view, ...
const Keywords<render::RenderJob>& view_keywords();
// The rest of `kinema render`'s options: frames, numbering, video, warps, threads, ...
const Keywords<render::RenderJob>& render_keywords();
// `kinema strip`'s options.
const Keywords<render::StripJob>& strip_keywords();
// kinema.render of several clips: `kinema render`'s options for several motions.
const Keywords<render::SceneJob>& scene_keywords();
// `kinema still`'s options (the view's among them as view_keywords() sets them).
const Keywords<render::StillJob>& still_keywords();

// Sets `target` from `kwargs` through the tables, each keyword once; a TypeError names a
// keyword none of them has, as Python does for `function`.
template <class Target>
void apply_keywords(const py::kwargs& kwargs, Target& target, const char* function,
                    std::initializer_list<const Keywords<Target>*> tables) {
  for (auto [key, value] : kwargs) {
    const std::string name = py::str(key);
    const Keyword<Target>* found = nullptr;
    for (const Keywords<Target>* table : tables)
      for (const Keyword<Target>& keyword : *table)
        if (name == keyword.name) found = &keyword;
    if (!found)
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" +
                           name + "'");
    found->set(target, value);
  }
}

// "name=default: help" lines for a docstring.
template <class Target>
std::string describe_keywords(const Keywords<Target>& table) {
  std::string text;
  for (const Keyword<Target>& keyword : table)
    text +=
        "  " + std::string(keyword.name) + "=" + keyword.default_text + ": " + keyword.help + "\n";
  return text;
}

// The names, for the stub test (kinema._keywords).
void bind_keywords(py::module_& module);

}  // namespace kinema::python

#include "usage.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <optional>

#include "kinema/base/text.h"

namespace kinema::cli {
namespace {

std::string lowercase_first(std::string text) {
  if (!text.empty()) text[0] = char(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

// "a, b and c".
std::string spoken_list(const std::vector<std::string>& items, const char* last = " and ") {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i)
    text += (i == 0 ? "" : i + 1 == items.size() ? last : ", ") + items[i];
  return text;
}

// The options and flags that `command` takes, by every name ("--size", "-o"), those of its
// option groups (CLI11 keeps them as nameless subcommands) and of kinema itself, which
// are accepted after the command too.
std::vector<std::string> option_names(const CLI::App& command) {
  std::vector<std::string> names;
  const auto add = [&](const CLI::App& app) {
    for (const CLI::Option* option : app.get_options()) {
      for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
      for (const std::string& name : option->get_snames()) names.push_back("-" + name);
    }
    for (const CLI::App* group : app.get_subcommands({}))
      if (group->get_name().empty())
        for (const CLI::Option* option : group->get_options())
          for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
  };
  add(command);
  if (command.get_parent()) add(*command.get_parent());
  return names;
}

std::vector<std::string> command_names(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands({}))
    if (!command->get_name().empty()) names.push_back(command->get_name());
  return names;
}

// The option of `command` (or of its groups, or kinema's) that CLI11 calls `name`.
const CLI::Option* find_option(const CLI::App* command, const std::string& name) {
  for (const CLI::App* app = command; app; app = app->get_parent()) {
    std::vector<const CLI::App*> scopes{app};
    for (const CLI::App* group : app->get_subcommands({}))
      if (group->get_name().empty()) scopes.push_back(group);
    for (const CLI::App* scope : scopes)
      for (const CLI::Option* option : scope->get_options())
        if (option->get_name() == name || option->check_name(name)) return option;
  }
  return nullptr;
}

// "expected a whole number" for an option that holds one, and so on.
std::string expected_value(const CLI::Option* option) {
  const std::string type = option ? option->get_type_name() : "";
  if (type == "INT" || type == "UINT") return "expected a whole number";
  if (type == "FLOAT" || type == "NUMBER" || type == "POSITIVE") return "expected a number";
  if (!type.empty() && type != "TEXT") return "expected " + type;
  return "expected a value it takes";
}

// The part of `text` between `open` and `close`, or "".
std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const std::size_t begin = text.find(open);
  if (begin == std::string::npos) return "";
  const std::size_t end = text.find(close, begin + open.size());
  if (end == std::string::npos) return "";
  return text.substr(begin + open.size(), end - begin - open.size());
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.rfind(prefix, 0) == 0;
}

// A token on the command line that is an option, not a value such as "-30" or "-".
bool looks_like_option(const std::string& token) {
  return token.size() > 1 && token[0] == '-' &&
         !(std::isdigit(static_cast<unsigned char>(token[1])) || token[1] == '.');
}

// CLI11's validators say "Value 300 not in range 1 to 256" and "x not in {follow,fixed}".
std::string validation_message(const std::string& name, const std::string& message) {
  if (starts_with(message, "Value ") && message.find(" not in range ") != std::string::npos) {
    const std::string value = between(message, "Value ", " not in range ");
    const std::string range = message.substr(message.find(" not in range ") + 14);
    return name + ": expected a whole number from " + range + ", got " + quote(value);
  }
  const std::size_t set = message.find(" not in {");
  if (set != std::string::npos && message.back() == '}') {
    std::vector<std::string> members = CLI::detail::split(between(message, "{", "}"), ',');
    return name + ": expected " + spoken_list(members, " or ") + ", got " +
           quote(message.substr(0, set));
  }
  return name + ": " + message;
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
  // Three rows of the dynamic programme: the swap looks two rows back.
  std::vector<std::size_t> before(b.size() + 1), previous(b.size() + 1), current(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    current[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        current[j] = std::min(current[j], before[j - 2] + 1);
    }
    before.swap(previous);
    previous.swap(current);
  }
  return previous[b.size()];
}

std::optional<std::string> closest_name(std::string_view typed,
                                        const std::vector<std::string>& candidates) {
  const std::string_view bare = typed.substr(std::min(typed.find_first_not_of('-'), typed.size()));
  if (bare.empty()) return std::nullopt;
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const std::string& candidate : candidates) {
    if (candidate == typed) continue;
    const std::size_t distance = edit_distance(typed, candidate);
    // "--cam" for "--camera": a beginning counts as close as one edit.
    const bool beginning = bare.size() >= 2 && starts_with(candidate, std::string(typed));
    const std::size_t score = beginning ? 1 : distance;
    if (score <= std::max<std::size_t>(1, bare.size() / 3) && (!best || score < best_distance)) {
      best = candidate;
      best_distance = score;
    }
  }
  return best;
}

const CLI::App* selected_command(const CLI::App& app) {
  for (const CLI::App* command : app.get_subcommands())
    if (!command->get_name().empty()) return command;
  return nullptr;
}

namespace {

// What CLI11 could not place explains most errors, whichever it raised first ("A
// subcommand is required" when the command's name was mistyped): an unknown option, an
// unexpected argument or an unknown command. None when every token was placed.
std::optional<std::string> unplaced_message(const CLI::App& app, const CLI::App* command) {
  const std::vector<std::string> extras = app.remaining(true);
  for (const std::string& token : extras) {
    if (!looks_like_option(token)) continue;
    const std::string name = token.substr(0, token.find('='));
    std::string text = "unknown option " + quote(name);
    if (const auto guess = closest_name(name, option_names(command ? *command : app)))
      text += "; did you mean '" + *guess + "'?";
    return text;
  }
  if (extras.empty()) return std::nullopt;
  if (command) return "unexpected argument " + quote(extras.front());
  std::string text = "unknown command " + quote(extras.front());
  if (const auto guess = closest_name(extras.front(), command_names(app)))
    return text + "; did you mean '" + *guess + "'?";
  return text + " (the commands are " + spoken_list(command_names(app)) + ")";
}

std::optional<std::string> required_message(const CLI::App& app, const CLI::App* command,
                                            const std::string& what) {
  if (!command && starts_with(what, "A subcommand"))
    return "no command given (the commands are " + spoken_list(command_names(app)) + ")";
  // Option groups: "Exactly 1 option from [--map,--speed,--fps] is required[ and 2 were
  // given]", "Requires at most 1 options be given from [...]".
  const std::string group = between(what, "[", "]");
  if (!group.empty()) {
    const std::vector<std::string> names = CLI::detail::split(group, ',');
    if (what.find("were given") != std::string::npos || starts_with(what, "Requires at most"))
      return "give only one of " + spoken_list(names, " or ");
    return "give one of " + spoken_list(names, " or ");
  }
  const std::size_t is_required = what.rfind(" is required");
  if (is_required != std::string::npos) return "missing " + what.substr(0, is_required);
  return std::nullopt;
}

std::optional<std::string> conversion_message(const CLI::App* command, const std::string& what) {
  if (starts_with(what, "Could not convert: ")) {
    const std::string rest = what.substr(19);
    const std::size_t equals = rest.find(" = ");
    const std::string name = rest.substr(0, equals);
    const std::string value = equals == std::string::npos ? "" : rest.substr(equals + 3);
    return name + ": " + expected_value(find_option(command, name)) + ", got " + quote(value);
  }
  const std::size_t colon = what.find(": ");
  if (colon != std::string::npos && (what.find("for a flag") != std::string::npos ||
                                     what.find("true/false") != std::string::npos))
    return what.substr(0, colon) + ": a flag takes no value (or true, false, 1, 0)";
  return std::nullopt;
}

// "Expected exactly 1 arguments to --output, got 2", "--size: 1 required TEXT missing".
std::string argument_count_message(const std::string& what) {
  std::string name = between(what, " arguments to ", ", got");
  if (name.empty()) return what.substr(0, what.find(':')) + ": needs a value";
  const std::string got = what.substr(what.rfind(", got ") + 6);
  if (got == "0") return name + ": needs a value";
  return name + ": given " + got + " values; it takes one";
}

}  // namespace

std::string usage_message(const CLI::App& app, const CLI::ParseError& error) {
  const CLI::App* command = selected_command(app);
  if (const auto unplaced = unplaced_message(app, command)) return *unplaced;
  const std::string what = error.what();
  const std::string type = error.get_name();
  if (type == "RequiredError")
    if (const auto message = required_message(app, command, what)) return *message;
  if (type == "ConversionError")
    if (const auto message = conversion_message(command, what)) return *message;
  if (type == "ValidationError") {
    const std::size_t colon = what.find(": ");
    if (colon != std::string::npos)
      return validation_message(what.substr(0, colon), what.substr(colon + 2));
  }
  if (type == "ArgumentMismatch") return argument_count_message(what);
  if (type == "ExcludesError") {
    const std::size_t excludes = what.find(" excludes ");
    if (excludes != std::string::npos)
      return what.substr(0, excludes) + " and " + what.substr(excludes + 10) +
             " do not go together";
  }
  if (type == "RequiresError") {
    const std::size_t requires_at = what.find(" requires ");
    if (requires_at != std::string::npos)
      return what.substr(0, requires_at) + " goes with " + what.substr(requires_at + 10);
  }
  return lowercase_first(what);
}

std::string with_option_hint(const std::string& message) {
  // (file.h's read_file, strip.h's render_strip.)
  if (message.find(": larger than the input limit of ") != std::string::npos)
    return message + " (--max-input-size raises it)";
  // (read_positions.h.)
  if (message.find("joint positions need their chain") != std::string::npos ||
      message.find(" joints, the file ") != std::string::npos)
    return message + " (--chain, --parents)";
  if (message.find("a chain is for joint positions") != std::string::npos)
    return message + " (--chain, --parents and --joint-names are for .npy and positions CSV)";
  if (message.find("fewer columns or smaller cells") != std::string::npos)
    return message + " (--columns, --cell)";
  return message;
}

void print_usage_error(const CLI::App& app, const std::string& message) {
  const CLI::App* command = selected_command(app);
  const std::string who = command ? "kinema " + command->get_name() : "kinema";
  std::fprintf(stderr, "%s: %s (see '%s --help')\n", who.c_str(),
               escape_for_terminal(message).c_str(), who.c_str());
}

void add_help_command(CLI::App& app) {
  auto name = std::make_shared<std::string>();
  CLI::App* help = app.add_subcommand("help", "Show the help of kinema, or of one command");
  help->add_option("COMMAND", *name, "The command");
  help->callback([&app, name] {
    if (name->empty()) {
      // Not app.help(), which shows the command being run: this one.
      std::fputs(
          app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal).c_str(),
          stdout);
      return;
    }
    for (const CLI::App* command : app.get_subcommands({})) {
      if (command->get_name() == *name) {
        std::fputs(command->help(app.get_name()).c_str(), stdout);
        return;
      }
    }
    std::string text = "unknown command " + quote(*name);
    if (const auto guess = closest_name(*name, command_names(app)))
      throw UsageError(text + "; did you mean '" + *guess + "'?");
    throw UsageError(text + " (the commands are " + spoken_list(command_names(app)) + ")");
  });
}

}  // namespace kinema::cli

#include "app/cli/help.hpp"

#include <sys/ioctl.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>

#include "app/cli/commands.hpp"
#include "app/cli/options.hpp"
#include "preylab/version.hpp"

namespace preylab::app {
namespace {

constexpr std::size_t kMinHelpWidth = 60;
constexpr std::size_t kMaxHelpWidth = 120;
constexpr std::size_t kDefaultHelpWidth = 80;

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  std::string word;
  while (in >> word)
    words.push_back(word);
  return words;
}

// Every node of the command tree, root first, depth first in definition order.
void collect_commands(const CLI::App* app, std::vector<const CLI::App*>& out) {
  out.push_back(app);
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; })) {
    collect_commands(sub, out);
  }
}

std::vector<const CLI::App*> subcommands_of(const CLI::App* app) {
  return app->get_subcommands([](const CLI::App*) { return true; });
}

// The subcommand of `node` called `word` (by name or alias), or nullptr.
const CLI::App* find_subcommand(const CLI::App* node, const std::string& word) {
  const auto subs = subcommands_of(node);
  const auto match = std::find_if(subs.begin(), subs.end(),
                                  [&](const CLI::App* sub) { return sub->check_name(word); });
  return match == subs.end() ? nullptr : *match;
}

// "preylab stats friedman" for the friedman node.
std::string command_path(const CLI::App* app) {
  std::string path = app->get_name();
  for (const CLI::App* parent = app->get_parent(); parent != nullptr;
       parent = parent->get_parent()) {
    path = parent->get_name() + " " + path;
  }
  return path;
}

std::string page_name(const CLI::App* app) {
  std::string name = command_path(app);
  std::replace(name.begin(), name.end(), ' ', '-');
  return name;
}

std::vector<const CLI::Option*> visible_options(const CLI::App* app) {
  return app->get_options(
      [](const CLI::Option* opt) { return !opt->get_group().empty() && !opt->get_positional(); });
}

std::vector<const CLI::Option*> positionals_of(const CLI::App* app) {
  return app->get_options([](const CLI::Option* opt) { return opt->get_positional(); });
}

// "-s, --study" (short and long names as the user types them).
std::string option_names(const CLI::Option* opt) {
  std::string names;
  for (const std::string& s : opt->get_snames())
    names += (names.empty() ? "-" : ", -") + s;
  for (const std::string& l : opt->get_lnames())
    names += (names.empty() ? "--" : ", --") + l;
  return names;
}

std::vector<std::string> long_and_short_flags(const CLI::Option* opt) {
  std::vector<std::string> flags;
  for (const std::string& l : opt->get_lnames())
    flags.push_back("--" + l);
  for (const std::string& s : opt->get_snames())
    flags.push_back("-" + s);
  return flags;
}

bool takes_value(const CLI::Option* opt) {
  return opt->get_type_size() != 0;
}

// The values an option accepts, when CLI11 knows them (IsMember/IsIn put "{a,b,c}" in the type
// name); empty when any value goes (a file name, a number).
std::vector<std::string> option_choices(const CLI::Option* opt) {
  static const std::regex kChoices(R"(\{([^}]*)\})");
  std::smatch match;
  const std::string type = opt->get_type_name();
  std::vector<std::string> choices;
  if (std::regex_search(type, match, kChoices)) {
    std::stringstream list(match[1].str());
    std::string item;
    while (std::getline(list, item, ',')) {
      item.erase(0, item.find_first_not_of(' '));
      if (!item.empty())
        choices.push_back(item);
    }
  }
  return choices;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string command_list(const CLI::App* node) {
  std::string list;
  for (const CLI::App* sub : subcommands_of(node)) {
    list += (list.empty() ? "" : ", ") + sub->get_name();
  }
  return list;
}

class WrappingFormatter : public CLI::Formatter {
 public:
  std::string make_option(const CLI::Option* opt, bool is_positional) const override {
    return entry(make_option_name(opt, is_positional) + make_option_opts(opt),
                 make_option_desc(opt));
  }

  std::string make_subcommand(const CLI::App* sub) const override {
    return entry(sub->get_display_name(), summary_of(sub->get_description()));
  }

  std::string make_description(const CLI::App* app) const override {
    const std::string description = app->get_description();
    return description.empty() ? "" : wrap_text(description, help_width(), 0) + "\n\n";
  }

  std::string make_footer(const CLI::App* app) const override {
    const std::string footer = app->get_footer();
    return footer.empty() ? "" : "\n" + wrap_text(footer, help_width(), 0) + "\n";
  }

 private:
  // Two-column entry: the name padded to the column width, the text wrapped to the terminal.
  std::string entry(const std::string& name_text, const std::string& description) const {
    const std::size_t column = get_column_width();
    std::string out = "  " + name_text;
    if (description.empty())
      return out + "\n";
    if (out.size() >= column) {
      out += "\n" + std::string(column, ' ');
    } else {
      out += std::string(column - out.size(), ' ');
    }
    return out + wrap_text(description, help_width(), column) + "\n";
  }
};

// roff text: backslashes escaped, a leading '.' or '\'' neutralised so it is never a request.
std::string roff(const std::string& text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\''))
      out += "\\&";
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
    line_start = c == '\n';
  }
  return out;
}

std::string exit_status_section() {
  return ".SH EXIT STATUS\n"
         ".TP\n.B 0\nok\n"
         ".TP\n.B 1\nusage error\n"
         ".TP\n.B 2\ninput rejected (nothing written)\n"
         ".TP\n.B 3\ninternal error\n"
         ".TP\n.B 4\n"
         "\\fBvalidate \\-\\-fail\\-on\\fR and the overall verdict is at least that bad (the "
         "report is written first)\n";
}

std::string man_page(const CLI::App* app) {
  const std::string path = command_path(app);
  std::string title = page_name(app);
  std::transform(title.begin(), title.end(), title.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  std::ostringstream page;
  // No date: a page must be byte-identical from one build of the same version to the next.
  page << ".TH " << roff(title) << " 1 \"\" \"preylab " << kVersion << "\" \"preylab manual\"\n";
  page << ".SH NAME\n"
       << roff(page_name(app)) << " \\- " << roff(summary_of(app->get_description())) << "\n";

  page << ".SH SYNOPSIS\n.B " << roff(path) << "\n";
  const auto subs = subcommands_of(app);
  if (!subs.empty())
    page << "\\fICOMMAND\\fR\n";
  if (!visible_options(app).empty())
    page << "[\\fIOPTIONS\\fR]\n";
  for (const CLI::Option* pos : positionals_of(app)) {
    page << "[\\fI" << roff(pos->get_name(true)) << "\\fR"
         << (pos->get_expected_max() > 1 ? "...]" : "]") << "\n";
  }

  if (!app->get_description().empty()) {
    page << ".SH DESCRIPTION\n" << roff(app->get_description()) << "\n";
  }
  if (!subs.empty()) {
    page << ".SH COMMANDS\n";
    for (const CLI::App* sub : subs) {
      page << ".TP\n.B " << roff(sub->get_name()) << "\n"
           << roff(summary_of(sub->get_description())) << " See \\fB" << roff(page_name(sub))
           << "\\fR(1).\n";
    }
  }
  const auto positionals = positionals_of(app);
  const auto options = visible_options(app);
  if (!positionals.empty() || !options.empty())
    page << ".SH OPTIONS\n";
  for (const CLI::Option* pos : positionals) {
    page << ".TP\n.I " << roff(pos->get_name(true)) << "\n" << roff(pos->get_description()) << "\n";
  }
  for (const CLI::Option* opt : options) {
    page << ".TP\n.B " << roff(option_names(opt));
    if (takes_value(opt))
      page << " \\fI" << roff(opt->get_type_name()) << "\\fR";
    page << "\n" << roff(opt->get_description());
    if (opt->get_required())
      page << " (required)";
    if (!opt->get_default_str().empty())
      page << " Default: " << roff(opt->get_default_str()) << ".";
    page << "\n";
  }
  page << exit_status_section();
  page << ".SH SEE ALSO\n";
  std::vector<std::string> related;
  if (app->get_parent() != nullptr)
    related.push_back(page_name(app->get_parent()));
  for (const CLI::App* sub : subs)
    related.push_back(page_name(sub));
  if (app->get_parent() == nullptr)
    related.push_back("preylab-gui");
  for (std::size_t i = 0; i < related.size(); ++i) {
    page << "\\fB" << roff(related[i]) << "\\fR(1)" << (i + 1 < related.size() ? ",\n" : "\n");
  }
  page << "The documents under /usr/share/doc/preylab (formats, statistics, validation).\n";
  return page.str();
}

// Shell-quoted for a single-quoted bash/zsh word.
std::string single_quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

// "text" with ':' escaped, for zsh's _describe.
std::string zsh_describe_item(const std::string& name, const std::string& description) {
  std::string escaped_name;
  for (const char c : name) {
    if (c == ':')
      escaped_name += '\\';
    escaped_name += c;
  }
  std::string flat = description;
  std::replace(flat.begin(), flat.end(), '\n', ' ');
  return escaped_name + ":" + flat;
}

struct CompletionNode {
  std::string key;  // command path, e.g. "preylab stats"
  std::vector<std::string> commands;
  std::vector<std::string> command_items;  // name:summary
  std::vector<std::string> flags;
  std::vector<std::string> flag_items;  // flag:description
  std::vector<std::string> value_flags;
  std::map<std::string, std::vector<std::string>> choices;  // flag -> values
};

std::vector<CompletionNode> completion_nodes(const CLI::App& app) {
  std::vector<const CLI::App*> all;
  collect_commands(&app, all);
  std::vector<CompletionNode> nodes;
  for (const CLI::App* cmd : all) {
    CompletionNode node;
    node.key = command_path(cmd);
    for (const CLI::App* sub : subcommands_of(cmd)) {
      node.commands.push_back(sub->get_name());
      node.command_items.push_back(
          zsh_describe_item(sub->get_name(), summary_of(sub->get_description())));
    }
    for (const CLI::Option* opt : visible_options(cmd)) {
      for (const std::string& flag : long_and_short_flags(opt)) {
        node.flags.push_back(flag);
        node.flag_items.push_back(zsh_describe_item(flag, opt->get_description()));
        if (takes_value(opt)) {
          node.value_flags.push_back(flag);
          const auto values = option_choices(opt);
          if (!values.empty())
            node.choices[flag] = values;
        }
      }
    }
    nodes.push_back(std::move(node));
  }
  return nodes;
}

}  // namespace

std::size_t help_width() {
  std::size_t width = 0;
  if (const char* columns = std::getenv("COLUMNS"); columns != nullptr) {
    width = static_cast<std::size_t>(std::strtoul(columns, nullptr, 10));
  }
  if (width == 0) {
    winsize size{};
    if (isatty(STDOUT_FILENO) != 0 && ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0) {
      width = size.ws_col;
    }
  }
  if (width == 0)
    width = kDefaultHelpWidth;
  return std::clamp(width, kMinHelpWidth, kMaxHelpWidth);
}

std::string wrap_text(const std::string& text, std::size_t width, std::size_t indent) {
  const std::size_t room = width > indent + 20 ? width - indent : 20;
  std::string out;
  std::istringstream lines(text);
  std::string line;
  bool first_line = true;
  while (std::getline(lines, line)) {
    if (!first_line)
      out += "\n" + std::string(indent, ' ');
    first_line = false;
    const std::size_t lead = std::min(line.find_first_not_of(' '), line.size());
    std::size_t used = lead;
    out += std::string(lead, ' ');
    bool line_empty = true;
    for (const std::string& word : split_words(line)) {
      if (!line_empty && used + 1 + word.size() > room) {
        out += "\n" + std::string(indent + lead, ' ');
        used = lead;
        line_empty = true;
      }
      if (!line_empty) {
        out += ' ';
        ++used;
      }
      out += word;
      used += word.size();
      line_empty = false;
    }
  }
  return out;
}

std::string summary_of(const std::string& description) {
  std::string first = description.substr(0, description.find('\n'));
  for (const std::string end : {". ", "; ", ": "}) {
    const auto at = first.find(end);
    if (at != std::string::npos)
      first = first.substr(0, at);
  }
  while (!first.empty() && (first.back() == '.' || first.back() == ' '))
    first.pop_back();
  return first;
}

void use_wrapping_help(CLI::App& app) {
  auto formatter = std::make_shared<WrappingFormatter>();
  formatter->column_width(30);
  formatter->label("SUBCOMMAND", "COMMAND");
  formatter->label("SUBCOMMANDS", "COMMANDS");
  formatter->label("Subcommands", "Commands");
  app.formatter(formatter);
}

std::optional<std::string> unknown_command_message(const CLI::App& app,
                                                   const std::vector<std::string>& args) {
  const CLI::App* node = &app;
  for (const std::string& token : args) {
    if (token.empty() || token.front() == '-')
      return std::nullopt;  // options from here on
    if (const CLI::App* sub = find_subcommand(node, token)) {
      node = sub;
      continue;
    }
    const auto subs = subcommands_of(node);
    if (subs.empty() || !positionals_of(node).empty())
      return std::nullopt;
    std::string closest;
    std::size_t best = 3;  // suggest only a near miss: at most 2 edits, or a prefix
    for (const CLI::App* sub : subs) {
      const std::size_t distance =
          sub->get_name().rfind(token, 0) == 0 ? 0 : edit_distance(token, sub->get_name());
      if (distance < best) {
        best = distance;
        closest = sub->get_name();
      }
    }
    std::string message = "unknown command '" + token + "' for '" + command_path(node) +
                          "'; valid commands: " + command_list(node);
    if (!closest.empty())
      message += " (did you mean '" + closest + "'?)";
    return message + "; see `preylab help`";
  }
  if (node->get_require_subcommand_min() > 0) {
    return "'" + command_path(node) + "' needs a command: " + command_list(node) +
           "; see `preylab help" +
           (node == &app ? std::string("`") : " " + command_path(node).substr(8) + "`");
  }
  return std::nullopt;
}

void write_man_pages(const CLI::App& app, const std::string& directory) {
  std::filesystem::create_directories(directory);
  std::vector<const CLI::App*> all;
  collect_commands(&app, all);
  for (const CLI::App* cmd : all) {
    const std::filesystem::path file = std::filesystem::path(directory) / (page_name(cmd) + ".1");
    write_folder_file(file, man_page(cmd));
  }
}

std::string bash_completion(const CLI::App& app) {
  std::ostringstream script;
  script << "# bash completion for preylab, generated from its command definitions.\n"
            "declare -gA _preylab_commands _preylab_flags _preylab_value_flags _preylab_choices\n";
  for (const CompletionNode& node : completion_nodes(app)) {
    const std::string key = single_quoted(node.key);
    script << "_preylab_commands[" << key << "]=" << single_quoted(joined(node.commands, " "))
           << "\n";
    script << "_preylab_flags[" << key << "]=" << single_quoted(joined(node.flags, " ")) << "\n";
    script << "_preylab_value_flags[" << key << "]=" << single_quoted(joined(node.value_flags, " "))
           << "\n";
    for (const auto& [flag, values] : node.choices) {
      script << "_preylab_choices[" << single_quoted(node.key + " " + flag)
             << "]=" << single_quoted(joined(values, " ")) << "\n";
    }
  }
  script << R"(_preylab() {
  local cur="${COMP_WORDS[COMP_CWORD]}" prev="" node="preylab" i word
  ((COMP_CWORD > 0)) && prev="${COMP_WORDS[COMP_CWORD-1]}"
  for ((i = 1; i < COMP_CWORD; i++)); do
    word="${COMP_WORDS[i]}"
    if [[ " ${_preylab_commands[$node]} " == *" $word "* ]]; then node="$node $word"; fi
  done
  COMPREPLY=()
  if [[ -n "$prev" && " ${_preylab_value_flags[$node]} " == *" $prev "* ]]; then
    if [[ -n "${_preylab_choices[$node $prev]+set}" ]]; then
      mapfile -t COMPREPLY < <(compgen -W "${_preylab_choices[$node $prev]}" -- "$cur")
    else
      mapfile -t COMPREPLY < <(compgen -f -- "$cur")
    fi
    return 0
  fi
  if [[ "$cur" == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${_preylab_flags[$node]}" -- "$cur")
  elif [[ -n "${_preylab_commands[$node]}" ]]; then
    mapfile -t COMPREPLY < <(compgen -W "${_preylab_commands[$node]}" -- "$cur")
  else
    mapfile -t COMPREPLY < <(compgen -f -- "$cur")
  fi
  return 0
}
complete -o filenames -F _preylab preylab
)";
  return script.str();
}

std::string zsh_completion(const CLI::App& app) {
  std::ostringstream script;
  script << "#compdef preylab\n"
            "# zsh completion for preylab, generated from its command definitions.\n"
            "typeset -gA _preylab_commands _preylab_command_items _preylab_flag_items "
            "_preylab_value_flags _preylab_choices\n";
  auto lines = [](const std::vector<std::string>& items) {
    std::string out;
    for (const auto& item : items)
      out += (out.empty() ? "" : "\n") + item;
    return out;
  };
  for (const CompletionNode& node : completion_nodes(app)) {
    // zsh takes quotes in a subscript literally: entries are added as (key value) pairs.
    auto entry = [&](const char* table, const std::string& table_key, const std::string& value) {
      script << table << "+=(" << single_quoted(table_key) << " " << single_quoted(value) << ")\n";
    };
    entry("_preylab_commands", node.key, joined(node.commands, " "));
    entry("_preylab_command_items", node.key, lines(node.command_items));
    entry("_preylab_flag_items", node.key, lines(node.flag_items));
    entry("_preylab_value_flags", node.key, joined(node.value_flags, " "));
    for (const auto& [flag, values] : node.choices) {
      entry("_preylab_choices", node.key + " " + flag, joined(values, " "));
    }
  }
  script << R"(_preylab() {
  local node="preylab" i word prev="${words[CURRENT-1]}"
  local -a items
  for ((i = 2; i < CURRENT; i++)); do
    word="${words[i]}"
    if [[ " ${_preylab_commands[$node]} " == *" $word "* ]]; then node="$node $word"; fi
  done
  if [[ " ${_preylab_value_flags[$node]} " == *" $prev "* ]]; then
    if (( ${+_preylab_choices[$node $prev]} )); then
      items=(${=_preylab_choices[$node $prev]})
      compadd -a items
    else
      _files
    fi
    return
  fi
  if [[ "${words[CURRENT]}" == -* ]]; then
    items=("${(@f)_preylab_flag_items[$node]}")
    _describe -t options 'option' items
  elif [[ -n "${_preylab_commands[$node]}" ]]; then
    items=("${(@f)_preylab_command_items[$node]}")
    _describe -t commands 'command' items
  else
    _files
  fi
}
if [[ "$funcstack[1]" == "_preylab" ]]; then _preylab "$@"; else compdef _preylab preylab; fi
)";
  return script.str();
}

void add_help_command(CLI::App& app) {
  struct HelpOptions {
    std::vector<std::string> words;
    std::string man_directory;
    std::string completion_shell;
    std::string completion_directory;
  };
  auto o = std::make_shared<HelpOptions>();
  CLI::App* help = app.add_subcommand(
      "help",
      "Help on a command: `preylab help validate`, `preylab help stats friedman`. "
      "`preylab help --completion bash|zsh` prints a shell completion script (for example "
      "`source <(preylab help --completion bash)`).");
  help->add_option("command", o->words, "The command (and subcommand) to describe");
  help->add_option("--completion", o->completion_shell, "Print the completion script for a shell")
      ->check(CLI::IsMember({"bash", "zsh"}));
  // Hidden: used by the build to generate the man pages and the completion files.
  help->add_option("--man", o->man_directory, "Write one man page per command into DIR")->group("");
  help->add_option("--write-completions", o->completion_directory,
                   "Write DIR/preylab (bash) and DIR/_preylab (zsh)")
      ->group("");
  CLI::App* root = &app;
  help->callback([o, root] {
    if (!o->man_directory.empty())
      write_man_pages(*root, o->man_directory);
    if (!o->completion_directory.empty()) {
      const std::filesystem::path folder(o->completion_directory);
      write_folder_file(folder / "preylab", bash_completion(*root));
      write_folder_file(folder / "_preylab", zsh_completion(*root));
    }
    if (o->completion_shell == "bash")
      std::cout << bash_completion(*root);
    if (o->completion_shell == "zsh")
      std::cout << zsh_completion(*root);
    if (!o->man_directory.empty() || !o->completion_directory.empty() ||
        !o->completion_shell.empty()) {
      return;
    }
    const CLI::App* node = root;
    for (const std::string& word : o->words) {
      const CLI::App* sub = find_subcommand(node, word);
      if (sub == nullptr) {
        throw CommandFailure(kExitUsage, "no command '" + word + "' under '" + command_path(node) +
                                             "'; valid commands: " + command_list(node));
      }
      node = sub;
    }
    // Through the formatter, not App::help(): on the root that would describe `help` itself,
    // the subcommand being run.
    std::cout << node->get_formatter()->make_help(node, command_path(node),
                                                  CLI::AppFormatMode::Normal);
  });
}

}  // namespace preylab::app

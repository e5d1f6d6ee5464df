#include "command_line.hpp"

#include <boost/program_options.hpp>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "core/option_error.hpp"
#include "option_values.hpp"
#include "suggest.hpp"

namespace octometric::app {
namespace {

const char* const kExitCodes =
    "exit codes: 0 success, 2 bad option, 3 bad input, 4 resource limit, 1 other error\n";

// The option groups of the stages, in pipeline order: key prefix, --help title, and the
// options bound to the invocation's fields.
struct StageGroup {
  Stage stage;
  const char* prefix;
  const char* title;
  void (*add)(po::options_description&, Invocation&);
};

const StageGroup kStageGroups[kStageCount] = {
    {Stage::surface, "surface", "surface stage",
     [](po::options_description& d, Invocation& i) { add_surface_options(d, i.options.surface); }},
    {Stage::curvature, "curvature", "curvature stage",
     [](po::options_description& d, Invocation& i) {
       add_curvature_options(d, i.options.curvature);
     }},
    {Stage::octree, "octree", "octree stage",
     [](po::options_description& d, Invocation& i) { add_octree_options(d, i.options.octree); }},
    {Stage::skeleton, "skeleton", "skeleton stage",
     [](po::options_description& d, Invocation& i) {
       add_skeleton_options(d, i.options.skeleton);
     }},
    {Stage::sizing, "sizing",
     "sizing stage (size sources beyond the geometric metric; all off by default)",
     [](po::options_description& d, Invocation& i) { add_sizing_options(d, i.options.sizing); }},
    {Stage::metric, "metric", "metric stage",
     [](po::options_description& d, Invocation& i) { add_metric_options(d, i.options.metric); }},
    {Stage::hex, "hex",
     "hex stage (`run` goes on to it with hex.grid, hex.grid-from-field or hex.refine)",
     [](po::options_description& d, Invocation& i) { add_hex_options(d, i.options.hex); }},
    {Stage::tet, "tet", "tet stage",
     [](po::options_description& d, Invocation& i) { add_tet_options(d, i.options.tet); }},
    {Stage::exports, "export", "exports (export, and run with --export.formats)",
     [](po::options_description& d, Invocation& i) { add_export_options(d, i.exports); }},
};

constexpr EnumName<metric::Interpolation> kInterpolations[] = {
    {metric::Interpolation::cell, "cell"}, {metric::Interpolation::log_euclidean, "log-euclidean"}};

const char* interpolation_name(metric::Interpolation how) {
  return enum_name(kInterpolations, how);
}

metric::Interpolation parse_interpolation(const std::string& word) {
  return parse_enum(kInterpolations, OptionError{""}, "interpolation", word);
}

// The options outside the stages that `reads` (General flags) selects; --help, --threads
// and --quiet always.
void add_general_options(po::options_description& d, Invocation& inv, std::string& config,
                         unsigned reads) {
  d.add_options()("help,h", "show this help");
  if (reads & kOut)
    d.add_options()("out,o", po::value<std::string>(), "output folder (created if missing)");
  if (reads & kConfig)
    d.add_options()("config,c", po::value(&config),
                    "INI file with the same keys ([surface] feature-angle = 30); the keys of "
                    "stages this command does not run are ignored");
  if (reads & kSurface)
    d.add_options()("surface", po::value<std::string>(),
                    "the solid's surface, INPUT of the run that made FIELD (for the inside test)");
  if (reads & kField)
    d.add_options()("field", po::value<std::string>(), "the field (field.omf) the mesh follows");
  if (reads & kPoints)
    d.add_options()("points", po::value(&inv.points), "file of `x y z` lines (default: stdin)");
  if (reads & kInterpolation)
    d.add_options()("interpolation",
                    choice_of(inv.interpolation, interpolation_name, parse_interpolation),
                    "cell (constant per leaf) or log-euclidean (trilinear in log M)");
  d.add_options()("threads", value_of(inv.options.threads), "worker threads (0: all cores)");
  d.add_options()("quiet,q", po::bool_switch(&inv.quiet), "no progress lines on stderr");
}

// Every option the tool knows, and the ones the invocation's command reads.
struct Descriptions {
  explicit Descriptions(Invocation& inv);

  std::string config;
  po::options_description stages_all, stages;  // every stage's options; the command's
  po::options_description everything;          // every option (and the positional INPUT)
  po::options_description reads;               // the command's options (and INPUT)
  po::options_description visible;             // the command's options by group, for --help
};

Descriptions::Descriptions(Invocation& inv) {
  const Command& command = *inv.command;
  po::options_description general_all("general"), general("general"), hidden;
  add_general_options(general_all, inv, config, ~0u);
  add_general_options(general, inv, config, command.general);
  visible.add(general);
  for (const StageGroup& g : kStageGroups) {
    po::options_description group(g.title);
    g.add(group, inv);
    stages_all.add(group);
    if (!command.stages.has(g.stage)) continue;
    stages.add(group);
    visible.add(group);
  }
  hidden.add_options()("input", po::value<std::string>());
  everything.add(general_all).add(stages_all).add(hidden);
  reads.add(general).add(stages).add(hidden);
}

std::vector<std::string> long_names(const po::options_description& d) {
  std::vector<std::string> names;
  for (const auto& option : d.options())
    if (option->long_name() != "input") names.push_back(option->long_name());
  return names;
}

// `text` broken into lines of at most `width` characters, each after `indent` spaces but
// the first (which follows what the caller has written).
std::string wrap(std::string_view text, std::size_t indent, std::size_t width = 80) {
  std::istringstream words{std::string(text)};
  std::string out, word;
  std::size_t column = indent;
  bool first = true;
  while (words >> word) {
    if (!first && column + 1 + word.size() > width) {
      out += "\n" + std::string(indent, ' ');
      column = indent;
    } else if (!first) {
      out += ' ';
      ++column;
    }
    out += word;
    column += word.size();
    first = false;
  }
  return out + "\n";
}

std::string usage_text() {
  std::string usage = "usage: ";
  for (const Command& c : commands())
    usage += std::string(&c == commands().data() ? "" : "       ") + "octometric " +
             std::string(c.name) + " " + std::string(c.synopsis) + "\n";
  usage +=
      "\nTurns a triangulated solid (STL, OBJ, OFF, PLY, VTP) into an anisotropic metric\n"
      "field for meshing.\n\ncommands:\n";
  for (const Command& c : commands()) {
    const std::string name = "  " + std::string(c.name);
    usage += name + std::string(13 - name.size(), ' ') + wrap(c.description, 13);
  }
  return usage + "\nRun `octometric <command> --help` for the options of a command.\n\n" +
         kExitCodes;
}

std::string command_help(const Command& c, const po::options_description& visible) {
  std::ostringstream s;
  s << "usage: octometric " << c.name << " " << c.synopsis << "\n\n"
    << wrap(c.description, 0) << visible << "\n"
    << kExitCodes;
  return s.str();
}

// "the surface, curvature and hex stages" (what a command runs, for error messages).
std::string stages_text(const Command& c) {
  std::vector<std::string> names;
  for (const StageGroup& g : kStageGroups)
    if (c.stages.has(g.stage)) names.push_back(g.prefix);
  if (names.empty()) return "no stage options";
  std::string text = "the ";
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return text + " options";
}

}  // namespace

namespace {

po::parsed_options parse_arguments(const std::vector<std::string>& args, const Descriptions& d) {
  po::positional_options_description positional;
  positional.add("input", 1);
  try {
    return po::command_line_parser(args).options(d.everything).positional(positional).run();
  } catch (const po::unknown_option& e) {
    std::string name = e.get_option_name();
    name.erase(0, name.find_first_not_of('-'));
    std::vector<std::string> names = long_names(d.reads);  // the command's own first
    for (auto& n : long_names(d.everything)) names.push_back(std::move(n));
    throw BadOption(e.what() + did_you_mean(name, names, "--"));
  }
}

// BadOption for an option on the command line that the command does not read.
void check_reads(const po::parsed_options& parsed, const Descriptions& d, const Command& c) {
  for (const po::option& o : parsed.options) {
    if (o.string_key.empty() || d.reads.find_nothrow(o.string_key, false)) continue;
    const bool staged = o.string_key.find('.') != std::string::npos;
    throw BadOption("octometric " + std::string(c.name) + " does not read --" + o.string_key +
                    (staged ? ": it reads " + stages_text(c) : std::string()) +
                    " (see octometric " + std::string(c.name) + " --help)");
  }
}

// "[octree] h-min" for the key octree.h-min.
std::string ini_key(const std::string& key) {
  const auto dot = key.find('.');
  return dot == std::string::npos ? key : "[" + key.substr(0, dot) + "] " + key.substr(dot + 1);
}

// What to say of an unknown INI key: the nearest stage key to a key in a section; for a
// key outside every section (`threads = 2` above any [stage]), that the stage keys go
// under sections, with the sections that hold this one, or that a general option such as
// --threads goes on the command line.
std::string unknown_key_hint(const std::string& key, const Descriptions& d) {
  const std::vector<std::string> names = long_names(d.stages_all);
  if (key.find('.') != std::string::npos) {
    const std::string near = nearest_name(key, names);
    return near.empty() ? "" : " (did you mean " + ini_key(near) + "?)";
  }
  std::string hint = " outside any section: INI files hold the stage keys, under [stage] sections";
  if (key != "input" && d.everything.find_nothrow(key, false))
    return hint + " (--" + key + " goes on the command line)";
  std::vector<std::string> sections;
  for (const std::string& name : names) {
    const auto dot = name.find('.');
    if (dot != std::string::npos && name.compare(dot + 1, std::string::npos, key) == 0)
      sections.push_back(ini_key(name));
  }
  if (sections.empty()) return hint + " ([surface] feature-angle = 30)";
  hint += " (did you mean ";
  for (std::size_t i = 0; i < sections.size(); ++i)
    hint += (i == 0 ? "" : i + 1 == sections.size() ? " or " : ", ") + sections[i];
  return hint + "?)";
}

// The --config file: every stage's keys are known, those of the command's stages stored.
void store_config(const std::string& path, const Descriptions& d, po::variables_map& vm) {
  std::ifstream file(path);
  if (!file) throw BadOption(path + ": cannot open config file");
  try {
    const po::parsed_options parsed = po::parse_config_file(file, d.stages_all, true);
    po::parsed_options kept(&d.stages);
    for (const po::option& o : parsed.options) {
      if (o.unregistered)
        throw BadOption(path + ": unknown key " + ini_key(o.string_key) +
                        unknown_key_hint(o.string_key, d));
      if (d.stages.find_nothrow(o.string_key, false)) kept.options.push_back(o);
    }
    po::store(kept, vm);
  } catch (const po::error& e) {
    throw BadOption(path + ": " + e.what());
  }
}

// The positional argument and the general options, checked; then every stage's options.
void take_arguments(Invocation& inv, const po::variables_map& vm) {
  const Command& c = *inv.command;
  const std::string usage = "octometric " + std::string(c.name) + " " + std::string(c.synopsis);
  inv.exports_requested = vm.count("export.formats") && !vm["export.formats"].defaulted();
  if (!vm.count("input"))
    throw BadOption("missing " + std::string(c.input) + " file (" + usage + ")");
  inv.input = vm["input"].as<std::string>();
  if (c.general & kOut) {
    if (!vm.count("out")) throw BadOption("missing --out DIR");
    inv.out_dir = vm["out"].as<std::string>();
  }
  if (c.general & kSurface) {
    if (!vm.count("surface"))
      throw BadOption("missing --surface INPUT: the inside test needs the solid (" + usage + ")");
    inv.surface = vm["surface"].as<std::string>();
  }
  if (c.general & kField) {
    if (!vm.count("field")) throw BadOption("missing --field FIELD.omf (" + usage + ")");
    inv.field = vm["field"].as<std::string>();
  }
  if (inv.options.threads < 0) throw BadOption("--threads must be >= 0");
  inv.options.validate();
  inv.exports.validate();
}

}  // namespace

Invocation parse_command_line(int argc, const char* const argv[]) {
  Invocation inv;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) throw BadOption("no command given\n" + usage_text());
  if (args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    inv.help_text = usage_text();
    return inv;
  }
  if (args[0] == "--version") {
    inv.help_text = "octometric 0.1.0\n";
    return inv;
  }
  inv.command = find_command(args[0]);
  if (!inv.command) {
    std::vector<std::string> names;
    for (const Command& c : commands()) names.emplace_back(c.name);
    throw BadOption("unknown command '" + args[0] + "'" + did_you_mean(args[0], names) +
                    " (run `octometric --help`)");
  }
  args.erase(args.begin());
  Descriptions d(inv);
  po::variables_map vm;
  try {
    po::parsed_options parsed = parse_arguments(args, d);
    for (const po::option& o : parsed.options)
      if (o.string_key == "help") {
        inv.help_text = command_help(*inv.command, d.visible);
        return inv;
      }
    check_reads(parsed, d, *inv.command);
    parsed.description = &d.reads;
    po::store(parsed, vm);
    if (vm.count("config")) store_config(vm["config"].as<std::string>(), d, vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw BadOption(e.what());
  }
  take_arguments(inv, vm);
  return inv;
}

}  // namespace octometric::app

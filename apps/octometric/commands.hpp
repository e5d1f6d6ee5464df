#pragma once
// The commands of the tool, in one table: each command's name, synopsis, description, the
// stages whose options it reads, the general options it reads and the function that runs
// it. The usage text, the check of the command name, `octometric <command> --help` and
// main's dispatch all read this table.
#include <initializer_list>
#include <span>
#include <string_view>

namespace octometric::app {

struct Invocation;

/// The stages that have options, in pipeline order.
enum class Stage : unsigned {
  surface,
  curvature,
  octree,
  skeleton,
  sizing,
  metric,
  hex,
  tet,
  exports
};
inline constexpr unsigned kStageCount = 9;

/// A set of stages.
class StageSet {
 public:
  constexpr StageSet(std::initializer_list<Stage> stages) {
    for (const Stage s : stages) bits_ |= 1u << unsigned(s);
  }
  constexpr bool has(Stage s) const { return (bits_ >> unsigned(s)) & 1u; }
  constexpr bool empty() const { return bits_ == 0; }

 private:
  unsigned bits_ = 0;
};

/// The general options beyond --help, --threads and --quiet, which every command reads.
enum General : unsigned {
  kOut = 1,             ///< --out DIR
  kConfig = 2,          ///< --config FILE (commands that read stage options)
  kSurface = 4,         ///< --surface INPUT (hex)
  kField = 8,           ///< --field FIELD (tet)
  kPoints = 16,         ///< --points FILE (query)
  kInterpolation = 32,  ///< --interpolation (query)
};

struct Command {
  std::string_view name;
  std::string_view synopsis;     ///< what follows `octometric <name> `
  std::string_view description;  ///< one paragraph, for --help
  StageSet stages;               ///< the stages whose options it reads
  unsigned general;              ///< the General options it reads
  std::string_view input;        ///< what its positional argument is: "INPUT" or "FIELD"
  void (*run)(const Invocation&);
};

/// Every command, in pipeline order.
std::span<const Command> commands();

/// The command called `name`, or nullptr.
const Command* find_command(std::string_view name);

}  // namespace octometric::app

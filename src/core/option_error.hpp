#pragma once
// The one shape of an option error, `--<stage>.<key> = <value>: must be <requirement>`,
// thrown as BadOption by every options' validate() and by the parsers of enum-valued
// options (their names listed once, in an EnumNames table).
#include <cstddef>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.hpp"

namespace octometric {

/// The option errors of one stage: `const OptionError bad{"hex"}; bad("relax", relax,
/// "in (0, 1]");` throws BadOption "--hex.relax = 0: must be in (0, 1]". An empty stage is
/// for the options outside every stage ("--threads = -1: ...").
struct OptionError {
  std::string_view stage;

  template <typename T>
  [[noreturn]] void operator()(std::string_view key, const T& value,
                               std::string_view requirement) const {
    std::ostringstream s;
    s << "--" << stage << (stage.empty() ? "" : ".") << key << " = " << value << ": must be "
      << requirement;
    throw BadOption(s.str());
  }
};

/// One value of an enum-valued option and the word for it on the command line.
template <typename E>
struct EnumName {
  E value;
  const char* name;
};

/// The word for `value` in `names` ("?" if it is not listed).
template <typename E, std::size_t N>
const char* enum_name(const EnumName<E> (&names)[N], E value) {
  for (const auto& n : names)
    if (n.value == value) return n.name;
  return "?";
}

/// The value whose word is `text`; otherwise BadOption "--<stage>.<key> = <text>: must be
/// a, b or c".
template <typename E, std::size_t N>
E parse_enum(const EnumName<E> (&names)[N], const OptionError& bad, std::string_view key,
             const std::string& text) {
  std::string words;
  for (std::size_t i = 0; i < N; ++i) {
    if (text == names[i].name) return names[i].value;
    words += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(names[i].name);
  }
  bad(key, text, words);
}

}  // namespace octometric

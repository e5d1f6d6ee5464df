#pragma once
// The value semantics every option of the tool is made of, so that each is one line in
// its stage's add_<stage>_options: the default printed as a person writes it (`1e-07`,
// `0.9`, `true`, `30`: number_text), angles in degrees at the command line and in INI
// files but radians in the option structs (core/angles.hpp), enum values by their words.
#include <boost/program_options.hpp>
#include <string>
#include <type_traits>

#include "core/angles.hpp"

namespace octometric::app {

namespace po = boost::program_options;

/// The shortest text that reads back as `v` (printf's %g with the fewest digits, 1 to 17,
/// that round-trips, and no exponent between 1e-4 and 1e16): 1e-07, 0.9, 30, 22.5.
std::string number_text(double v);

/// How a default is printed in --help.
inline std::string default_text(bool v) {
  return v ? "true" : "false";
}
inline std::string default_text(double v) {
  return number_text(v);
}
inline std::string default_text(const std::string& v) {
  return v;
}
template <typename T>
requires std::is_integral_v<T> std::string default_text(T v) {
  return std::to_string(v);
}

/// Stores into `target`; its current value is the default.
template <typename T>
po::typed_value<T>* value_of(T& target) {
  return po::value(&target)->default_value(target, default_text(target));
}

/// A boolean that a bare `--key` sets to true (`--key false` still works).
inline po::typed_value<bool>* flag_of(bool& target) {
  return value_of(target)->implicit_value(true, "true");
}

/// An angle given in degrees and stored in radians (the default printed in degrees).
inline po::typed_value<double>* degrees_of(double& radians) {
  const double degrees = to_degrees(radians);
  return po::value<double>()
      ->default_value(degrees, number_text(degrees))
      ->notifier([&radians](double d) { radians = to_radians(d); });
}

/// An enum given by its word: `name` prints a value, `parse` reads one (and throws
/// BadOption naming the key for any other word).
template <typename E>
po::typed_value<std::string>* choice_of(E& target, const char* (*name)(E),
                                        E (*parse)(const std::string&)) {
  return po::value<std::string>()
      ->default_value(name(target))
      ->notifier([&target, parse](const std::string& word) { target = parse(word); });
}

}  // namespace octometric::app

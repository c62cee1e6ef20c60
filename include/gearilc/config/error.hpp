#pragma once
// A bad config (or targets file, or override): what() is the one line
// `file:line:col: key.path: message`, or `key.path: message` where no file position exists.

#include <stdexcept>

namespace gearilc {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gearilc

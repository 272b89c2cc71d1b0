// One error type for everything a user can get wrong: a one-line message, a non-zero exit.
#pragma once

#include <stdexcept>
#include <string>

namespace specaa {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace specaa

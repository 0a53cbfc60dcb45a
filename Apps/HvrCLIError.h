// The error that hybrid-render's steps throw: a message for stderr and the exit code.
#ifndef HvrCLIError_h
#define HvrCLIError_h

#include <stdexcept>
#include <string>

namespace hvr
{
/// Exit codes: 2 for a bad command line, 1 for bad input files or failures while running.
class CLIError : public std::runtime_error
{
public:
  explicit CLIError(const std::string& message, int code = 2)
    : std::runtime_error(message)
    , Code(code)
  {
  }
  int Code;
};
} // namespace hvr

#endif

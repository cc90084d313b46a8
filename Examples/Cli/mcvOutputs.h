// mcvOutputs.h -- the command line's outputs, safe: every output path is checked before any work
// (its folder writable; not a directory, a device or another non-regular file; not read-only;
// not the same file as an input or as another output), and all are written under temporary
// names and renamed only after every one succeeded, so a failure removes or replaces no
// existing file.
#ifndef mcvOutputs_h
#define mcvOutputs_h

#include <string>
#include <vector>

namespace mcvcli
{
// False with the reason naming the path and the problem.
bool CheckOutputs(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs,
  std::string& why);

// Temporary files beside their targets, renamed over them by Commit(); those not committed are
// removed on destruction.
class StagedOutputs
{
public:
  ~StagedOutputs();
  // The temporary name to write `target` under.
  std::string Stage(const std::string& target);
  // Renames every staged file over its target; false (with the reason) at the first failure.
  bool Commit(std::string& why);

private:
  std::vector<std::pair<std::string, std::string>> Staged; // (temporary, target)
};
} // namespace mcvcli

#endif

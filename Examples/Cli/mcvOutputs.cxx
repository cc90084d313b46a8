#include "mcvOutputs.h"

#include <csignal>
#include <fcntl.h>
#include <cstdio>
#include <cstring>
#include <sys/stat.h>
#include <unistd.h>

namespace mcvcli
{
namespace
{
std::string Folder(const std::string& path)
{
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

bool CheckOne(const std::string& path, std::string& why)
{
  if (path.empty() || path.back() == '/')
  {
    why = "cannot write '" + path + "': not a file name";
    return false;
  }
  const std::string dir = Folder(path);
  struct stat folder;
  if (::stat(dir.c_str(), &folder) != 0 || !S_ISDIR(folder.st_mode) ||
    ::access(dir.c_str(), W_OK) != 0)
  {
    why = "cannot write '" + path + "': folder '" + dir + "' does not exist or is not writable";
    return false;
  }
  // access() says yes to root everywhere (even in /proc): create and remove a probe file, as the
  // write will.
  const std::string probe = path + ".probe-" + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0)
  {
    why = "cannot write '" + path + "': no file can be created in folder '" + dir + "'";
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  struct stat file;
  if (::lstat(path.c_str(), &file) != 0)
  {
    return true; // a new file
  }
  if (S_ISDIR(file.st_mode))
  {
    why = "cannot write '" + path + "': it is a directory";
    return false;
  }
  if (!S_ISREG(file.st_mode))
  {
    why =
      "cannot write '" + path + "': it exists and is not a regular file (a device, a link, a pipe)";
    return false;
  }
  // By its mode, not access(): root may write anywhere, but a read-only file says "keep me".
  if ((file.st_mode & (S_IWUSR | S_IWGRP | S_IWOTH)) == 0 || ::access(path.c_str(), W_OK) != 0)
  {
    why = "cannot write '" + path + "': the existing file is read-only";
    return false;
  }
  return true;
}

// The temporary files being written, for the signal handler: an interrupted write (Ctrl-C,
// SIGTERM, SIGHUP) removes them before the process ends, so no partial file is left.
constexpr int kMaxStaged = 8;
char gStaged[kMaxStaged][4096];

extern "C" void RemoveStagedAndExit(int signal)
{
  for (auto& path : gStaged)
  {
    if (path[0] != '\0')
    {
      ::unlink(path);
    }
  }
  ::_exit(128 + signal);
}

void Register(const std::string& temporary)
{
  for (auto& path : gStaged)
  {
    if (path[0] == '\0' && temporary.size() < sizeof(path))
    {
      std::memcpy(path, temporary.c_str(), temporary.size() + 1);
      break;
    }
  }
  for (int signal : { SIGINT, SIGTERM, SIGHUP })
  {
    std::signal(signal, RemoveStagedAndExit);
  }
}

void Unregister(const std::string& temporary)
{
  for (auto& path : gStaged)
  {
    if (temporary == path)
    {
      path[0] = '\0';
    }
  }
}

bool SameFile(const std::string& a, const std::string& b)
{
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
    sa.st_ino == sb.st_ino;
}
} // namespace

bool CheckOutputs(
  const std::vector<std::string>& outputs, const std::vector<std::string>& inputs, std::string& why)
{
  for (size_t i = 0; i < outputs.size(); ++i)
  {
    if (!CheckOne(outputs[i], why))
    {
      return false;
    }
    for (const std::string& input : inputs)
    {
      if (!input.empty() && (input == outputs[i] || SameFile(input, outputs[i])))
      {
        why = "cannot write '" + outputs[i] + "': it is the input '" + input + "'";
        return false;
      }
    }
    for (size_t j = 0; j < i; ++j)
    {
      if (outputs[j] == outputs[i] || SameFile(outputs[j], outputs[i]))
      {
        why = "two outputs are the same file '" + outputs[i] + "'";
        return false;
      }
    }
  }
  return true;
}

StagedOutputs::~StagedOutputs()
{
  for (const auto& staged : this->Staged)
  {
    std::remove(staged.first.c_str());
    Unregister(staged.first);
  }
}

std::string StagedOutputs::Stage(const std::string& target)
{
  std::string temporary = target + ".partial-" + std::to_string(::getpid());
  Register(temporary);
  this->Staged.emplace_back(temporary, target);
  return temporary;
}

bool StagedOutputs::Commit(std::string& why)
{
  for (auto& staged : this->Staged)
  {
    if (std::rename(staged.first.c_str(), staged.second.c_str()) != 0)
    {
      why = "cannot write '" + staged.second + "': renaming the finished file failed";
      return false;
    }
    Unregister(staged.first);
    staged.first.clear();
  }
  this->Staged.clear();
  return true;
}
} // namespace mcvcli

#include "atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace granflow
{
void write_file_atomically(const std::string &path, const std::string &content)
{
  // The temporary name carries the pid so concurrent runs (MPI ranks, sweeps) never collide.
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int         fd  = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot create '" + tmp + "': " + std::strerror(errno));
  const char *data      = content.data();
  std::size_t remaining = content.size();
  while (remaining > 0)
  {
    const ssize_t n = ::write(fd, data, remaining);
    if (n < 0)
    {
      if (errno == EINTR)
        continue;
      const std::string reason = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write '" + tmp + "': " + reason);
    }
    data += n;
    remaining -= static_cast<std::size_t>(n);
  }
  // fsync before rename: after a crash the file is either the old one or the complete new one.
  if (::fsync(fd) != 0 || ::close(fd) != 0)
  {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot flush '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
  {
    const std::string reason = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + reason);
  }
}



AtomicOutputFile::AtomicOutputFile(std::string path_)
    : path(std::move(path_))
{
}



void AtomicOutputFile::commit()
{
  if (committed)
    return;
  write_file_atomically(path, buffer.str());
  committed = true;
}
} // namespace granflow

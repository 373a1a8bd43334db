#include "catalog/writer_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace jamfarm {

namespace {
std::string holder_text() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return "jamfarm pid " + std::to_string(getpid()) + " on " + host + " since " + when;
}
}  // namespace

WriterLock::WriterLock(const std::string& catalog_path) : path_(catalog_path + ".lock") {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw std::runtime_error(path_ + ": cannot create the catalog's lock file (" + std::strerror(errno) +
                             "): the catalog's directory must be writable to run into it");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char buf[512] = {0};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw std::runtime_error(path_ + ": cannot lock the catalog (" + std::strerror(err) + ")");
    const std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("another process");
    throw std::runtime_error(catalog_path + " is being written by " + holder +
                             ": one run or resume at a time per catalog (wait for it, or stop it with SIGUSR1 "
                             "and resume)");
  }
  const std::string me = holder_text();
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    // The lock holds without the note; only the message to a second writer is poorer.
  }
}

std::optional<std::string> WriterLock::holder(const std::string& catalog_path) {
  const std::string path = catalog_path + ".lock";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;  // never locked (or by a jamfarm before the lock existed)
  std::optional<std::string> out;
  if (::flock(fd, LOCK_SH | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
    char buf[512] = {0};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    out = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("another process");
  }
  ::close(fd);  // also drops the shared lock, if it was taken
  return out;
}

WriterLock::~WriterLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock (the file stays: removing it would race a new locker)
}

}  // namespace jamfarm

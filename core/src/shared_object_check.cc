#include "shared_object_check.h"

#include <elf.h>
#include <fcntl.h>
#include <link.h>  // ElfW
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <vector>

namespace cairn {
namespace internal {
namespace {

#if defined(__x86_64__)
constexpr int kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kMachine = EM_AARCH64;
#else
constexpr int kMachine = -1;  // not checked
#endif
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr unsigned char kByteOrder = ELFDATA2LSB;
#else
constexpr unsigned char kByteOrder = ELFDATA2MSB;
#endif
constexpr unsigned char kClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;

// Reads `size` bytes at `offset`; false when the file has fewer.
bool ReadAt(int fd, uint64_t offset, void* out, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n =
        pread(fd, static_cast<char*>(out) + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

Status Refuse(const std::string& why) {
  return Status::InvalidArgument("not a loadable shared library: " + why);
}

Status CheckOpened(int fd) {
  struct stat info {};
  if (fstat(fd, &info) != 0) return Status::IoError(std::strerror(errno));
  if (!S_ISREG(info.st_mode)) return Refuse("not a regular file");
  const uint64_t file_size = static_cast<uint64_t>(info.st_size);

  ElfW(Ehdr) header;
  if (!ReadAt(fd, 0, &header, sizeof(header)) ||
      std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0) {
    return Refuse("no ELF header");
  }
  if (header.e_ident[EI_CLASS] != kClass || header.e_ident[EI_DATA] != kByteOrder) {
    return Refuse("ELF class or byte order of another machine");
  }
  if (kMachine >= 0 && header.e_machine != kMachine) {
    return Refuse("built for another architecture (ELF machine " +
                  std::to_string(header.e_machine) + ")");
  }
  if (header.e_type != ET_DYN)
    return Refuse("not a shared object (ELF type " + std::to_string(header.e_type) + ")");
  if (header.e_phentsize != sizeof(ElfW(Phdr)) || header.e_phnum == 0) {
    return Refuse("no program headers");
  }
  const uint64_t headers_end =
      static_cast<uint64_t>(header.e_phoff) + uint64_t{header.e_phnum} * header.e_phentsize;
  if (header.e_phoff > file_size || headers_end > file_size) {
    return Refuse("truncated: program headers end at byte " + std::to_string(headers_end) +
                  ", the file has " + std::to_string(file_size));
  }
  std::vector<ElfW(Phdr)> segments(header.e_phnum);
  if (!ReadAt(fd, header.e_phoff, segments.data(), segments.size() * sizeof(ElfW(Phdr)))) {
    return Refuse("program headers unreadable");
  }
  for (size_t i = 0; i < segments.size(); ++i) {
    const ElfW(Phdr)& segment = segments[i];
    if (segment.p_type != PT_LOAD) continue;
    const uint64_t end = static_cast<uint64_t>(segment.p_offset) + segment.p_filesz;
    if (end < segment.p_offset || end > file_size) {
      return Refuse("truncated: loadable segment " + std::to_string(i) + " ends at byte " +
                    std::to_string(end) + ", the file has " + std::to_string(file_size));
    }
  }
  return Status::Ok();
}

}  // namespace

Status CheckLoadableSharedObject(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    return Status::NotFound("cannot open plugin: " + path + ": " + std::strerror(errno));
  }
  const Status status = CheckOpened(fd);
  close(fd);
  return status;
}

}  // namespace internal
}  // namespace cairn

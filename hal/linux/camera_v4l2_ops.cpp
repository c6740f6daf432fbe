// The V4L2 seam's default: the real libc (see v4l2_ops.hpp).
#include "v4l2_ops.hpp"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace hal {
namespace linux_v4l2 {
namespace {

int libc_open(const char* path, int flags) { return ::open(path, flags); }
int libc_close(int fd) { return ::close(fd); }
int libc_ioctl(int fd, unsigned long request, void* argument) { return ::ioctl(fd, request, argument); }
void* libc_mmap(void* address, size_t length, int protection, int flags, int fd, off_t offset) {
    return ::mmap(address, length, protection, flags, fd, offset);
}
int libc_munmap(void* address, size_t length) { return ::munmap(address, length); }
int libc_poll(pollfd* fds, nfds_t count, int timeout_ms) { return ::poll(fds, count, timeout_ms); }

const Ops kLibc = {libc_open, libc_close, libc_ioctl, libc_mmap, libc_munmap, libc_poll};
const Ops* g_ops = &kLibc;

}  // namespace

const Ops& ops() { return *g_ops; }
void set_ops(const Ops* table) { g_ops = table != nullptr ? table : &kLibc; }
const Ops& libc_ops() { return kLibc; }

}  // namespace linux_v4l2
}  // namespace hal

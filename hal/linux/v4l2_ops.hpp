//! \file v4l2_ops.hpp
//! Internal to hal/linux: the seam between the V4L2 camera and the kernel.
//!
//! Every system call camera_v4l2.cpp makes goes through this table (VLC's
//! modules/access/v4l2/lib.c does the same to switch to libv4l2; libxcam's
//! fake_v4l2_device overrides ioctl and poll the same way). The default is
//! the real libc; the tests install a fake V4L2 device
//! (tests/hal_linux/fake_v4l2_device.hpp). Each function behaves like its
//! libc namesake: -1 (MAP_FAILED for mmap) and errno on failure.
//! Not part of the HAL interface.
#pragma once

#include <cstddef>
#include <poll.h>
#include <sys/types.h>

namespace hal {
namespace linux_v4l2 {

struct Ops {
    int (*open)(const char* path, int flags);
    int (*close)(int fd);
    int (*ioctl)(int fd, unsigned long request, void* argument);
    void* (*mmap)(void* address, size_t length, int protection, int flags, int fd, off_t offset);
    int (*munmap)(void* address, size_t length);
    int (*poll)(pollfd* fds, nfds_t count, int timeout_ms);
};

//! The table in use.
const Ops& ops();
//! Installs another table (a test's fake device); nullptr restores libc.
//! The table must outlive its use.
void set_ops(const Ops* table);
//! The libc table.
const Ops& libc_ops();

}  // namespace linux_v4l2
}  // namespace hal

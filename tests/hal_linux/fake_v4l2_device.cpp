// The fake V4L2 device (see fake_v4l2_device.hpp).
#include "fake_v4l2_device.hpp"

#include <cerrno>
#include <cstring>
#include <sys/mman.h>

#include "../../hal/linux/v4l2_ops.hpp"

namespace fake_v4l2 {
namespace {

// Where buffer i's mmap offset starts (any distinct page-aligned values do).
constexpr off_t kOffsetStride = 0x100000;
constexpr uint32_t kMaxWidth = 640;
constexpr uint32_t kMaxHeight = 480;
constexpr uint32_t kMinSide = 16;
constexpr uint32_t kPage = 4096;

enum class Owner : uint8_t { user, queued, done };

struct Buffer {
    Owner owner;
    uint32_t bytes_used;
    uint32_t sequence;
    uint32_t flags;
    uint64_t order;  // FIFO position
};

struct Device {
    Config config;
    State state;
    Buffer buffers[kMaxBuffers];
    uint64_t next_order;
    int dequeue_error;
    bool unplugged;
};

Device g_device;
alignas(4096) uint8_t g_memory[kMaxBuffers][kBufferBytes];

int fail(int error_number) {
    errno = error_number;
    return -1;
}

uint32_t bytes_per_pixel(uint32_t fourcc) { return fourcc == V4L2_PIX_FMT_YUYV ? 2u : 3u; }

uint32_t buffer_length() {
    const uint32_t size = g_device.state.pix.sizeimage;
    return (size + kPage - 1) / kPage * kPage;
}

void count_queues() {
    g_device.state.queued = 0;
    g_device.state.done = 0;
    for (uint32_t i = 0; i < g_device.state.buffers; ++i) {
        if (g_device.buffers[i].owner == Owner::queued) ++g_device.state.queued;
        if (g_device.buffers[i].owner == Owner::done) ++g_device.state.done;
    }
}

// The oldest buffer with this owner, or -1.
int oldest(Owner owner) {
    int found = -1;
    for (uint32_t i = 0; i < g_device.state.buffers; ++i) {
        if (g_device.buffers[i].owner == owner &&
            (found < 0 || g_device.buffers[i].order < g_device.buffers[found].order)) {
            found = static_cast<int>(i);
        }
    }
    return found;
}

int do_s_fmt(v4l2_format* format) {
    if (format->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
    if (g_device.state.streaming || g_device.state.buffers > 0) return fail(EBUSY);
    ++g_device.state.s_fmt_calls;
    v4l2_pix_format& pix = format->fmt.pix;
    bool known = false;
    for (int i = 0; i < g_device.config.format_count; ++i) {
        if (g_device.config.formats[i] == pix.pixelformat) known = true;
    }
    if (!known) {
        if (g_device.config.s_fmt_rejects_unknown) return fail(EINVAL);
        pix.pixelformat = g_device.config.formats[0];
    }
    if (g_device.config.forced_width != 0) {
        pix.width = g_device.config.forced_width;
        pix.height = g_device.config.forced_height;
    } else {
        pix.width = pix.width < kMinSide ? kMinSide : (pix.width > kMaxWidth ? kMaxWidth : pix.width);
        pix.height = pix.height < kMinSide ? kMinSide : (pix.height > kMaxHeight ? kMaxHeight : pix.height);
    }
    if (pix.pixelformat == V4L2_PIX_FMT_YUYV) pix.width &= ~1u;
    pix.field = V4L2_FIELD_NONE;
    pix.bytesperline = pix.width * bytes_per_pixel(pix.pixelformat) + g_device.config.row_padding_bytes;
    pix.sizeimage = pix.bytesperline * pix.height;
    pix.colorspace = V4L2_COLORSPACE_SMPTE170M;
    g_device.state.pix = pix;
    return 0;
}

int do_reqbufs(v4l2_requestbuffers* request) {
    if (request->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || request->memory != V4L2_MEMORY_MMAP) return fail(EINVAL);
    if (g_device.state.streaming) return fail(EBUSY);
    if (g_device.config.reqbufs_error != 0) return fail(g_device.config.reqbufs_error);
    if (request->count == 0) {
        g_device.state.buffers = 0;
        count_queues();
        return 0;
    }
    uint32_t count = g_device.config.granted_buffers != 0 ? g_device.config.granted_buffers : request->count;
    if (count > kMaxBuffers) count = kMaxBuffers;
    request->count = count;
    g_device.state.buffers = count;
    for (uint32_t i = 0; i < count; ++i) g_device.buffers[i] = Buffer{Owner::user, 0, 0, 0, 0};
    count_queues();
    return 0;
}

int do_querybuf(v4l2_buffer* buffer) {
    if (buffer->index >= g_device.state.buffers) return fail(EINVAL);
    buffer->length = buffer_length();
    buffer->m.offset = static_cast<uint32_t>(kOffsetStride * (buffer->index + 1));
    buffer->flags = g_device.buffers[buffer->index].owner == Owner::queued ? V4L2_BUF_FLAG_QUEUED : 0;
    return 0;
}

int do_qbuf(v4l2_buffer* buffer) {
    if (buffer->index >= g_device.state.buffers || buffer->memory != V4L2_MEMORY_MMAP) return fail(EINVAL);
    Buffer& b = g_device.buffers[buffer->index];
    if (b.owner != Owner::user) return fail(EINVAL);
    b.owner = Owner::queued;
    b.order = g_device.next_order++;
    count_queues();
    return 0;
}

int do_dqbuf(v4l2_buffer* buffer) {
    if (g_device.dequeue_error != 0) return fail(g_device.dequeue_error);
    if (!g_device.state.streaming) return fail(EINVAL);
    const int index = oldest(Owner::done);
    if (index < 0) return fail(EAGAIN);
    Buffer& b = g_device.buffers[index];
    b.owner = Owner::user;
    buffer->index = static_cast<uint32_t>(index);
    buffer->bytesused = b.bytes_used;
    buffer->sequence = b.sequence;
    buffer->flags = b.flags | V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    buffer->field = V4L2_FIELD_NONE;
    buffer->timestamp.tv_sec = 12;
    buffer->timestamp.tv_usec = static_cast<suseconds_t>(b.sequence);
    buffer->length = buffer_length();
    count_queues();
    return 0;
}

int fake_open(const char* path, int flags) {
    if (std::strcmp(path, g_device.config.path) != 0) return fail(ENOENT);
    if (g_device.state.open) return fail(EBUSY);
    g_device.state.open = true;
    g_device.state.open_flags = flags;
    ++g_device.state.opens;
    return kFd;
}

int fake_close(int fd) {
    if (fd != kFd || !g_device.state.open) return fail(EBADF);
    g_device.state.open = false;
    g_device.state.streaming = false;
    g_device.state.buffers = 0;  // the kernel frees them with the last descriptor
    ++g_device.state.closes;
    count_queues();
    return 0;
}

int fake_ioctl(int fd, unsigned long request, void* argument) {
    if (fd != kFd || !g_device.state.open) return fail(EBADF);
    if (g_device.unplugged) return fail(ENODEV);
    switch (request) {
        case VIDIOC_QUERYCAP: {
            if (g_device.config.querycap_fails) return fail(ENOTTY);
            v4l2_capability* cap = static_cast<v4l2_capability*>(argument);
            std::memset(cap, 0, sizeof *cap);
            std::memcpy(cap->driver, "fake", 5);
            std::memcpy(cap->card, "Fake framegrabber", 18);
            cap->capabilities = g_device.config.capabilities;
            cap->device_caps = g_device.config.device_caps;
            return 0;
        }
        case VIDIOC_S_INPUT: {
            const int input = *static_cast<int*>(argument);
            if (input < 0 || input >= g_device.config.inputs) return fail(EINVAL);
            if (g_device.state.streaming) return fail(EBUSY);
            g_device.state.input = input;
            return 0;
        }
        case VIDIOC_S_STD: {
            if (g_device.config.standards == 0) return fail(ENODATA);
            const v4l2_std_id asked = *static_cast<v4l2_std_id*>(argument);
            if ((asked & g_device.config.standards) == 0) return fail(EINVAL);
            g_device.state.standard = asked & g_device.config.standards;
            return 0;
        }
        case VIDIOC_S_FMT: return do_s_fmt(static_cast<v4l2_format*>(argument));
        case VIDIOC_G_FMT: {
            v4l2_format* format = static_cast<v4l2_format*>(argument);
            format->fmt.pix = g_device.state.pix;
            return 0;
        }
        case VIDIOC_REQBUFS: return do_reqbufs(static_cast<v4l2_requestbuffers*>(argument));
        case VIDIOC_QUERYBUF: return do_querybuf(static_cast<v4l2_buffer*>(argument));
        case VIDIOC_QBUF: return do_qbuf(static_cast<v4l2_buffer*>(argument));
        case VIDIOC_DQBUF: return do_dqbuf(static_cast<v4l2_buffer*>(argument));
        case VIDIOC_STREAMON:
            if (g_device.state.buffers == 0) return fail(EINVAL);
            if (g_device.config.streamon_error != 0) return fail(g_device.config.streamon_error);
            g_device.state.streaming = true;
            ++g_device.state.stream_ons;
            return 0;
        case VIDIOC_STREAMOFF:
            // vb2: every buffer returns to the user, queued or filled; a
            // streaming error is cleared.
            g_device.state.streaming = false;
            ++g_device.state.stream_offs;
            for (uint32_t i = 0; i < g_device.state.buffers; ++i) g_device.buffers[i].owner = Owner::user;
            if (g_device.dequeue_error == EIO) g_device.dequeue_error = 0;
            count_queues();
            return 0;
        default: return fail(ENOTTY);
    }
}

void* fake_mmap(void* /*address*/, size_t length, int /*protection*/, int flags, int fd, off_t offset) {
    if (g_device.config.mmap_fails) {
        errno = ENOMEM;
        return MAP_FAILED;
    }
    const off_t slot = offset / kOffsetStride - 1;
    if (fd != kFd || (flags & MAP_SHARED) == 0 || offset % kOffsetStride != 0 || slot < 0 ||
        static_cast<uint32_t>(slot) >= g_device.state.buffers || length > buffer_length() || length > kBufferBytes) {
        errno = EINVAL;
        return MAP_FAILED;
    }
    ++g_device.state.mapped;
    return g_memory[slot];
}

int fake_munmap(void* /*address*/, size_t /*length*/) {
    --g_device.state.mapped;
    return 0;
}

int fake_poll(pollfd* fds, nfds_t count, int /*timeout_ms*/) {
    int ready = 0;
    for (nfds_t i = 0; i < count; ++i) {
        fds[i].revents = 0;
        if (fds[i].fd != kFd) continue;
        if (g_device.unplugged) {
            fds[i].revents = POLLHUP | POLLERR;
        } else if (g_device.dequeue_error != 0 || !g_device.state.streaming) {
            fds[i].revents = POLLERR;
        } else if (oldest(Owner::done) >= 0) {
            fds[i].revents = POLLIN | POLLRDNORM;
        }
        if (fds[i].revents != 0) ++ready;
    }
    return ready;
}

const hal::linux_v4l2::Ops kFakeOps = {fake_open, fake_close, fake_ioctl, fake_mmap, fake_munmap, fake_poll};

}  // namespace

void install(const Config& config) {
    g_device = Device{};
    g_device.config = config;
    g_device.state.input = -1;
    hal::linux_v4l2::set_ops(&kFakeOps);
}

void uninstall() { hal::linux_v4l2::set_ops(nullptr); }

State state() { return g_device.state; }

bool push_frame(uint32_t sequence, uint32_t flags, uint8_t fill, long bytes_used) {
    const int index = oldest(Owner::queued);
    if (index < 0 || !g_device.state.streaming) return false;
    Buffer& b = g_device.buffers[index];
    const uint32_t size = g_device.state.pix.sizeimage;
    for (uint32_t i = 0; i < size; ++i) g_memory[index][i] = static_cast<uint8_t>(fill + i);
    b.owner = Owner::done;
    b.bytes_used = bytes_used < 0 ? size : static_cast<uint32_t>(bytes_used);
    b.sequence = sequence;
    b.flags = flags;
    b.order = g_device.next_order++;
    count_queues();
    return true;
}

const uint8_t* buffer_memory(uint32_t index) { return g_memory[index]; }

void fail_dequeue(int error_number) { g_device.dequeue_error = error_number; }

void unplug() { g_device.unplugged = true; }

}  // namespace fake_v4l2
